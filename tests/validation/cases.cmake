# The validation and stability tests: name, case (under tutorials/),
# checker, label, timeout [s], then edits (file entry value) that make the
# CI version coarse or short.
gearsph_validation(hydrostatic validation/hydrostatic checkHydrostatic validation 900)
# An oil patch in free fall, at the pool tutorial's numerics (delta-SPH's
# hydrostatic correction in flight), 0.2 s: a rigid fall.
gearsph_validation(freeFall validation/freeFall checkFreeFall validation 300)
gearsph_validation(damBreak validation/damBreak checkDamBreak validation 900)
# The same with particle shifting (along the free surface there).
gearsph_validation(damBreakShifted validation/damBreak checkDamBreak validation 900
  system/sphDict particleShifting 4)
gearsph_validation(poiseuille validation/poiseuille checkChannel validation 900)
gearsph_validation(couette validation/couette checkChannel validation 900)
# The main job at 2 mm (the coarsest its teeth allow; the tutorial's own
# c0Factor 10, not -quick's 12) for 0.02 s, against postGearTemp and the
# run's health.
gearsph_validation(oilPool oilPool checkOilPool tutorial 900
  system/particleGenDict dx 2e-3
  system/sphDict settleTime 0.03
  system/controlDict endTime 0.02
  system/controlDict writeInterval 0.01)
# Conduction: two materials in contact (k ratio 10), steel against oil with
# real properties at the paper's dx and time (across a flat interface, and
# from a still gear through its outline), the square with cold walls.
gearsph_validation(conductionContact validation/conductionContact checkContact validation 300)
gearsph_validation(steelOil validation/steelOil checkContact validation 300)
gearsph_validation(steelGearOil validation/steelGearOil checkContact validation 300)
gearsph_validation(coldSquare validation/coldSquare checkColdSquare validation 300)
# Taylor-Green vortex (Re = 100, periodic) at 1/80 with particle shifting,
# h = 1.5 dx (its sphDict: at 1.2 dx the decay is 6.7 % fast): 1.7 %.
gearsph_validation(taylorGreen validation/taylorGreen checkTaylorGreen validation 600)
# The same at 1/40: 0.48 % (4.4 % at 1.2 dx with the analytic gradient,
# where clumps opened holes that looked like free surfaces).
gearsph_validation(taylorGreenCoarse validation/taylorGreen checkTaylorGreen validation 300
  system/particleGenDict dx 0.025)
# Taylor-Couette: a turning cylinder of gear particles inside a fixed wall,
# R1/20 (12 s on 2 threads): profile and both torques.
gearsph_validation(taylorCouette validation/taylorCouette checkTaylorCouette validation 300)
# A jet onto a turning gear, no gravity: exact fluid balance, no fluid in
# the gear, the jet reaches the tooth root at V_jet/V_tip = 2.
gearsph_validation(jetOnGear validation/jetOnGear checkJetOnGear validation 300)

# Hard cases (label stability), coarse: the paper's gear pair at dx 4 mm
# (module 8 mm, 30/22 teeth: the same size), checked by checkStability for
# finite fields, no fluid in a gear or behind a wall, density within
# maxDensityVariation and an exact fluid balance. Full-resolution variants:
# the same edits without dx/module/teeth (pool10xLong's c0 is for dx 4 mm:
# at the paper's dx, below, each c0 its stops ask for leads to a faster
# splash). Measured at the
# paper's dx (runValidation by hand, 2 threads, before kernelGradient: the
# analytic gradient, pool100xRamped at c0Factor 20): pool10xRamped passes
# (0.95 %, 24 s); jet10xGears passes at the c0 the jet's strike takes,
# 129 m/s (0.26 %, 26 s; before that rule c0Factor 20 gave 68 m/s and it
# stopped at 0.103 s asking for 159 m/s); pool100xRamped passes (2.2 %,
# 9.2 min; 6,271 of the 35,811 oil particles thrown out of the domain by
# 0.1 s, 64 squeezed out of the mesh; under latticeNormalised at the
# test's c0Factor 25: 1.07 %, 3.3 % at any step, 10.6 min, 4,178 thrown
# out, 51 squeezed out);
# jet100xGears stops at 0.158 s (c0 527 m/s, 3.5 min): oil flung off the
# teeth at 57 m/s strikes the pinion, and the stop asks for c0 >= 1,390 m/s
# (given c0 1400, from t = 0 or restarted from 0.15 s, it passes: 2.2 %,
# 11.7 and 5.4 min); under latticeNormalised it stops at 0.133 s asking
# for 1,044 m/s, and given c0 1400 from 0.13 s it passes (3.0 %, 3.6 min);
# pool10xLong passes at c0Factor 100 (197 m/s; 0.62 %, 35 min; under
# latticeNormalised 0.55 %, 1.75 % at any step, 29.7 min;
# docs/hardCases.md gives the command); at c0Factor 50 (98 m/s) two builds of
# the leak reached 0.8 s (1.6 and 2.1 % at the writes, 17.5-18.8 min) and
# the code now stops at 0.711 s asking for 191 m/s (given it from 0.7 s,
# it passes: 1.5 %); without the leak, at c0Factor 50 it stopped at
# 0.520 s asking for 189 m/s, given 190 from 0.5 s at 0.798 s asking for
# 342, given 345 from 0.75 s it reached 0.8 s: the oil squeezed out of the
# 2D mesh left faster the stiffer it was (docs/hardCases.md).
set(stabilityGears
  system/particleGenDict dx 4e-3
  system/gearDict gears/wheel/module 8e-3
  system/gearDict gears/wheel/teeth 30
  system/gearDict gears/pinion/module 8e-3
  system/gearDict gears/pinion/teeth 22
  system/sphDict settleTime 0.02)
# The sanity check of validation.md: the pool at rest with the gears not
# turning (c0 from the free fall alone), 0.4 s: below 1 % at every step,
# nothing moves. The gears of the hard cases, the tutorial's settling.
gearsph_validation(poolAtRest oilPool checkPoolAtRest validation 300
  system/particleGenDict dx 4e-3
  system/gearDict gears/wheel/module 8e-3
  system/gearDict gears/wheel/teeth 30
  system/gearDict gears/pinion/module 8e-3
  system/gearDict gears/pinion/teeth 22
  system/gearDict gears/wheel/speed 0
  system/controlDict endTime 0.4
  system/controlDict writeInterval 0.05)
# The gears at 10x the paper's speed in the pool, ramped up over 0.01 s.
# (Started suddenly the solver refuses them up front: SolverRunTest.)
set(stabilityPool10x ${stabilityGears}
  system/gearDict gears/wheel/speed 150
  system/gearDict gears/wheel/rampTime 0.01)
# c0Factor 20: at 10 the splash off the 2 m/s teeth compressed the oil 5 %.
gearsph_validation(pool10xRamped oilPool checkStability stability 600 ${stabilityPool10x}
  system/sphDict c0Factor 20
  system/controlDict endTime 0.04
  system/controlDict writeInterval 0.01)
# The long run: the same for 0.8 s, two turns of the wheel (and about 3
# of the pinion), with the axial leak out of the mesh (faceWidth 0.04, ten
# modules of the paper's gears; the pinion takes the wheel's). At
# c0Factor 20 it stops at 0.28 s (0.39 s without the leak) on oil closing
# at 2.8 m/s on oil by the wheel's teeth in the pool, far from the mesh;
# the stop asks for c0 >= 88 m/s. At c0Factor 50 (103 m/s), with the
# default continuity (midpoint; at this c0 the strikes need no cushion), it
# passes, 0.54 % at the writes (70 s on 2 threads; 2.0 % and 90 s without
# the leak).
gearsph_validation(pool10xLong oilPool checkStability stability 900 ${stabilityPool10x}
  system/sphDict continuity midpoint
  system/sphDict c0Factor 50
  system/gearDict +gears/wheel/faceWidth 0.04
  system/controlDict endTime 0.8
  system/controlDict writeInterval 0.05)
# 100x (wheel 1500 rpm, tips 20 m/s, ramped over 0.001 s, c0Factor 25),
# 2.5 turns of the wheel. With the time-centred continuity: the pool
# tutorial's endOfDrift (chosen for the paper's c0, 17 m/s) stops here at
# t = 0.0403 s on an 8.1 % compression; c0 is 514 m/s, so the midpoint
# form needs no cushion (largest compression 4.0 % at any step, 49 s on 2
# threads). At c0Factor 20 (411 m/s) it stops at t = 1.7 ms on a 5.1 %
# squeeze in the mesh, asking for 1,024 m/s; with kernelGradient analytic,
# whose divergence is 3.6 % low, 20 passed (3.9 %).
gearsph_validation(pool100xRamped oilPool checkStability stability 600 ${stabilityGears}
  system/sphDict continuity midpoint
  system/gearDict gears/wheel/speed 1500
  system/gearDict gears/wheel/rampTime 0.001
  system/sphDict c0Factor 25
  system/controlDict endTime 0.1
  system/controlDict writeInterval 0.01)
# No pool: the jet onto the gears at 10x speed. (c0Factor 20, as it was
# tested before the tutorial's became 30; the jet's strike on the flanks
# takes c0 to 129 m/s anyway: 0.19 % at the writes, 2.4 s on 2 threads.)
gearsph_validation(jet10xGears oilJet checkStability stability 600 ${stabilityGears}
  system/sphDict settleTime 0
  system/sphDict c0Factor 20
  system/gearDict gears/wheel/speed 150
  system/controlDict endTime 0.12
  system/controlDict writeInterval 0.02)
# The jet tutorial as its ./Allrun -quick runs it (dx 2 mm, 0.2 s, c0Factor
# 50): at the tutorial's c0Factor 30 it stopped at t = 0.132 s on 5.1 %
# compression, the oil flung off the jet's landing striking the oil beside
# it (and the quick combined case alike).
gearsph_validation(jetQuick oilJet checkStability stability 600 -quick)
# The main job as the README runs it (tutorials/oilPool/Allrun -quick: dx
# 2 mm, 0.2 s, c0Factor 12; then at the paper's 10): a strike stopped it at 0.192 s once the
# viscous term lost its eta^2 (Session 34, reverted), which no test saw.
gearsph_validation(poolQuick oilPool checkStability stability 600 -quick)
# The same at 100x (wheel 1500 rpm): the jet reaches the teeth at 0.094 s,
# then six turns of the wheel (c0 528 m/s from the strike on the flanks;
# 2.4 % at the writes, 19 s on 2 threads; at 411 m/s, before, 3.8 %).
gearsph_validation(jet100xGears oilJet checkStability stability 600 ${stabilityGears}
  system/sphDict settleTime 0
  system/sphDict c0Factor 20
  system/gearDict gears/wheel/speed 1500
  system/gearDict gears/wheel/rampTime 0.001
  system/controlDict endTime 0.25
  system/controlDict writeInterval 0.01)
# A jet at 10 m/s onto the turning teeth (5x their tip speed).
gearsph_validation(jet10ms validation/jetOnGear checkStability stability 600
  system/jetDict speed 10
  system/controlDict endTime 0.006)
# And at 20 m/s (c0 800 m/s; 0.95 % at the writes, 9 s on 2 threads). At
# 40 m/s it passes as well: 0.23 %, 20 s.
gearsph_validation(jet20ms validation/jetOnGear checkStability stability 600
  system/jetDict speed 20
  system/controlDict endTime 0.006)
