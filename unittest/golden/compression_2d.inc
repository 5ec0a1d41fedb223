# Uniaxial compression of the 2D block between loading layers (4 rows) at a fixed strain rate.
region rlo block INF INF INF 3.5e-3 INF INF units box
region rhi block INF INF $((v_ny-4.5)*1e-3) INF INF INF units box
group lo region rlo
group hi region rhi
group ends union lo hi
group body subtract all ends
fix nve all nve
fix glo lo setforce NULL 0.0 NULL
fix ghi hi setforce NULL 0.0 NULL
variable vx atom 0.35*${rate}*(x-v_xc)
variable vy atom -${rate}*(y-v_yc)
velocity all set v_vx v_vy NULL units box
