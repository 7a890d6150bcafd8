#!/bin/sh
# A stand-in for ssh, for GNU Parallel's --ssh in tests/jobs_check.sh: it
# takes ssh's HOST [--] COMMAND... and runs COMMAND here, as ssh would on
# HOST: the words joined by spaces and read by the user's login shell, with
# SHELL set to that shell as sshd sets it (GNU Parallel's remote wrapper
# runs the job through $SHELL, and does nothing without one), so that the
# --sshloginfile form of a run is exercised without an ssh server.  Each
# host it is asked for is appended to $JOBS_SSH_LOG, if set.
host=${1:?jobs_ssh.sh: no host}
shift
[ "${1:-}" = "--" ] && shift
[ -n "${JOBS_SSH_LOG:-}" ] && echo "$host" >> "$JOBS_SSH_LOG"
SHELL=$(getent passwd "$(id -u)" | cut -d: -f7)
[ -x "${SHELL:-}" ] || SHELL=/bin/sh
export SHELL
exec "$SHELL" -c "$*"
