"""The application layer of co-simulation: a UVMMS scenario as a system of FMUs.

``scenario_run`` builds the units of a scenario (plant and controllers), wires them by
the project's variable names (``wiring``) and runs them on the generic FMI master in
``orchestrator/``, which knows nothing of vehicles and arms.
"""

from fmus.export_binary import UNPACK_HOOK as _HOOK
from fmus.export_binary import unpack_hook as _unpack_hook
from orchestrator.fmu_files import register_unpack_hook as _register

# The one thing uvmms asks of the generic master when it unpacks an FMU: a pythonfmu 0.7.0
# binary (a user's; ours carry the edited one) has its faulty exit destructor dropped in
# the copy this process loads, so that it cannot corrupt the heap at exit (docs/fmi-tools.md).
_register(_HOOK, _unpack_hook)
