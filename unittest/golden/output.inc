# Shared output of the golden scenes: every per-atom quantity at full precision and the
# global thermo values (pe, ke, virial) after the run; ${extra} names fix/compute columns.
write_dump all custom ${out}/atoms.dump id type x y z vx vy vz fx fy fz c_gold[*] ${extra} modify sort id format float %.17g
print "pe $(pe:%.17g) ke $(ke:%.17g) pxx $(pxx:%.17g) pyy $(pyy:%.17g) pzz $(pzz:%.17g) pxy $(pxy:%.17g) pxz $(pxz:%.17g) pyz $(pyz:%.17g) ${globals}" file ${out}/globals.txt screen no
