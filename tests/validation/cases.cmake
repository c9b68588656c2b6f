# The validation and stability tests: name, case (under tutorials/),
# checker, label, timeout [s], then edits (file entry value) that make the
# CI version coarse or short.
gearsph_validation(hydrostatic validation/hydrostatic checkHydrostatic validation 900)
gearsph_validation(damBreak validation/damBreak checkDamBreak validation 900)
gearsph_validation(poiseuille validation/poiseuille checkChannel validation 900)
gearsph_validation(couette validation/couette checkChannel validation 900)
# The main job at 2 mm (the coarsest its teeth allow) for 0.02 s, against
# postGearTemp and the run's health.
gearsph_validation(oilPool oilPool checkOilPool tutorial 900
  system/particleGenDict dx 2e-3
  system/sphDict settleTime 0.03
  system/controlDict endTime 0.02
  system/controlDict writeInterval 0.01)
# Conduction: two materials in contact (k ratio 10), steel against oil with
# real properties at the paper's dx and time, the square with cold walls.
gearsph_validation(conductionContact validation/conductionContact checkContact validation 300)
gearsph_validation(steelOil validation/steelOil checkContact validation 300)
gearsph_validation(coldSquare validation/coldSquare checkColdSquare validation 300)
# Taylor-Green vortex (Re = 100, periodic) at 1/80 with particle shifting.
gearsph_validation(taylorGreen validation/taylorGreen checkTaylorGreen validation 600)
# A jet onto a turning gear, no gravity: exact fluid balance, no fluid in
# the gear, the jet reaches the tooth root at V_jet/V_tip = 2.
gearsph_validation(jetOnGear validation/jetOnGear checkJetOnGear validation 300)
