"""One host process (fmpy): an arm and a vehicle FMU; N rounds of refused state buffers
(fmi2DeSerializeFMUstate) and of the vehicle's state given to the arm (fmi2SetFMUstate),
each asserted fmi2Error; then the arm's own state restores and it steps; the process then
exits normally. Prints "ok <number of calls that were not refused>".

usage: python tests/host/refuse_states.py ARM_FMU VEHICLE_FMU N"""
import sys
import numpy as np
from fmpy.fmi1 import FMICallException
from orchestrator.fmu import FmuInstance
arm_path, veh_path, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
def started(name, path):
    f = FmuInstance(name, path); f.setup(0.0, 10.0); f.enter_init(); f.exit_init(); return f
arm = started("arm1", arm_path); veh = started("vehicle", veh_path)
arm.do_step(0.0, 0.01)
st = arm.get_state(); blob = arm.fmu.serializeFMUstate(st); arm.free_state(st)
vst = veh.get_state()
bad = 0
for k in range(n):
    for data in (blob[:-9], bytes(64), b"\x80\x04junk" * 5):
        try:
            arm.fmu.deSerializeFMUstate(data); bad += 1
        except FMICallException as e:
            assert e.status == 3
    try:
        arm.fmu.fmi2SetFMUstate(arm.fmu.component, vst); bad += 1
    except FMICallException as e:
        assert e.status == 3
    arm.messages.clear()
s = arm.fmu.deSerializeFMUstate(blob); arm.set_state(s); arm.free_state(s)
arm.do_step(0.01, 0.01)
veh.free_state(vst); veh.close(); arm.close()
print("ok", bad)
