# Shared set-up of the 3D golden scenes: a granite prism of nx x ny x nz particles, dx = 1 mm,
# compressed or pulled along z between loading layers of 3 planes.
units si
dimension 3
boundary s s s
atom_style atomic
atom_modify map array
lattice sc 1e-3
region box block 0 ${nx} 0 ${ny} 0 ${nz}
create_box 1 box
region cells block 0 $(v_nx-0.5) 0 $(v_ny-0.5) 0 $(v_nz-0.5)
create_atoms 1 region cells
mass * $(2650.0*1e-9)
variable xc equal (v_nx-1)*1e-3/2
variable yc equal (v_ny-1)*1e-3/2
variable zc equal (v_nz-1)*1e-3/2
timestep 5e-8
region rlo block INF INF INF INF INF 2.5e-3 units box
region rhi block INF INF INF INF $((v_nz-3.5)*1e-3) INF units box
group lo region rlo
group hi region rhi
group ends union lo hi
group body subtract all ends
pair_style gpd/bond 1.5e-3
pair_coeff * * rock.gpd granite
fix nve all nve
fix glo lo setforce NULL NULL 0.0
fix ghi hi setforce NULL NULL 0.0
compute gold all gpd/atom sxx syy szz sxy nbond fragment
