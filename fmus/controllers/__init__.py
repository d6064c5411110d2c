"""Control units as FMUs (sampled data: outputs computed from the inputs at each
communication point and held over the step), wrapping ``uvmms_control`` unchanged."""
