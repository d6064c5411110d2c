"""uvmms_environment: the sea around the system, as a library.

The flow field (uniform current, depth profiles, linear waves), the tether and the seabed
with its contact. Like :mod:`uvmms_physics` it never imports fmpy or pythonfmu: the
environment FMUs (``fmus/environment/``), the monolithic reference and the tests all
evaluate these same models.
"""
