# Shared set-up of the 2D golden scenes: a granite block of nx x ny particles, dx = 1 mm.
units si
dimension 2
boundary s s p
atom_style atomic
atom_modify map array
lattice sq 1e-3
region box block 0 ${nx} 0 ${ny} -0.5 0.5
create_box ${ntypes} box
region cells block 0 $(v_nx-0.5) 0 $(v_ny-0.5) -0.5 0.5
create_atoms 1 region cells
mass * $(2650.0*1e-6)
variable xc equal (v_nx-1)*1e-3/2
variable yc equal (v_ny-1)*1e-3/2
timestep 5e-8
compute gold all gpd/atom sxx syy szz sxy nbond fragment
