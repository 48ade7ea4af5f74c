# Solver back-ends for the steering optimisation (eq. 8): added by the solver issue.
