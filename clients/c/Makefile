# The C example client of the external-controller protocol (docs/external-control.md).
# Needs libzmq's headers (Debian: libzmq3-dev). No FMA contraction: the same bits as the
# in-process controller.
CC ?= gcc
CFLAGS ?= -std=c11 -O2 -Wall -Wextra -ffp-contract=off

joint_pid_client: joint_pid_client.c uvmms_bridge.h
	$(CC) $(CFLAGS) -o $@ joint_pid_client.c -lzmq

clean:
	rm -f joint_pid_client
