# Sourced by bench/fe_exchange/run.sh and bench/snes_driver/run.sh: writes in.hload's plates.in
# (hload_plates_shell.in) for a W = 60 mm, H = 160 mm box, with the partner commands, divisions DIV_W x DIV_H per
# plate. usage: plates_in FILE DIV_W DIV_H
plates_in() {  # file div_w div_h: in.hload's plates.in (hload_plates_shell.in) for a W = 60 mm, H = 160 mm box
  cat > "$1" <<EOF
material E 7.0e10 nu 0.3 thickness 5.0e-4 density 2700.0
plate plate_left origin -0.00025 0 -0.02 axis_u 0 0 1 axis_v 0 1 0 size 0.2 0.06 divisions $3 $2
plate plate_right origin 0.06025 0.06 -0.02 axis_u 0 0 1 axis_v 0 -1 0 size 0.2 0.06 divisions $3 $2
fix plate_left.u0 clamp
fix plate_right.u0 clamp
fix plate_left.u1 ry 0
fix plate_right.u1 ry 0
tie plate_left.u1 plate_right.u1 ux
elemset plate_left_sand box -0.01025 0.00975 -1 1.06 0 0.16
elemset plate_right_sand box 0.05025 0.07025 -1 1.06 0 0.16
pressure plate_left_sand 50000.0
pressure plate_right_sand 50000.0
analysis static nonlinear tangent_reuse 10
partner plate plate_left sand_side -1
partner plate plate_right sand_side -1
partner head plate_left.u1 ux velocity 0.05
partner motion extrapolate
partner reaction plate_left.u1
partner reaction plate_left.u0
partner reaction plate_right.u0
partner reaction plate_right.u1
EOF
}
