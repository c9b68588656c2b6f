# The validation and stability tests: name, case, checker, label, timeout [s],
# then edits (file entry value) that make the CI version coarse or short.
gearsph_validation(hydrostatic hydrostatic checkHydrostatic validation 900)
gearsph_validation(damBreak damBreak checkDamBreak validation 900)
gearsph_validation(poiseuille poiseuille checkChannel validation 900)
gearsph_validation(couette couette checkChannel validation 900)
