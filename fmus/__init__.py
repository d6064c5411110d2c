"""FMI 2.0 co-simulation units (pythonfmu) around the physics library and the controllers.

Layout: ``common/`` the slave base and variable tables; ``vehicle/``, ``manipulator/`` the
plant units of the intermediate approach; ``controllers/`` the control units; ``build``
turns a system or scenario file into .fmu files.
"""
