"""`python -m railhopf` (and the `railhopf` script) runs the command line."""

import signal
import sys

_exit_status = [0]
_start_signal = [0]  # the signal that stopped the start-up (0: none)


def _command_ended() -> bool:
    common = sys.modules.get("railhopf.cli._common")  # partly imported when the signal comes in its import
    return bool(getattr(common, "COMMAND_STATE", {}).get("ended"))


def _outside_command(signum: int, _frame: object) -> None:
    """Ctrl-C or SIGTERM while no command's handlers are installed: before the command starts
    (nothing to keep: exit at once), or after it ended with its outputs written (exit 130 or 143
    all the same, saying so, as a batch system expects of a signalled process)."""
    if _command_ended():
        if not _exit_status[0]:
            sys.stderr.write("interrupted: the run had ended, its outputs written\n")
            _exit_status[0] = 128 + signum
        return
    sys.stderr.write("interrupted: stopped before a result\n")
    _start_signal[0] = signum
    raise SystemExit(128 + signum)


def run() -> None:
    """The command line. It ends without the interpreter's teardown of its modules (0.2-0.6 s with
    numpy, scipy and the kernel, in which a signal would kill the process instead of giving its exit
    status), so that an interrupted run exits within a second of the signal."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _outside_command)
    try:
        from railhopf.cli import main

        if _start_signal[0]:  # an import swallowed the start-up's exit
            raise SystemExit(128 + _start_signal[0])
        main()
    except SystemExit as exc:
        if isinstance(exc.code, str):
            sys.stderr.write(exc.code + "\n")
        code = 1 if isinstance(exc.code, str) else int(exc.code or 0)
        _exit_status[0] = code or _exit_status[0]
    except BaseException:
        if not _start_signal[0]:
            raise
        # the start-up's SystemExit raised inside an import (the kernel's module initialisation
        # turns it into ImportError): the signal's exit, already said, without the traceback
        _exit_status[0] = 128 + _start_signal[0]
    import atexit
    import os

    _flush()
    atexit._run_exitfuncs()  # pools', stores' and loggers' clean-up, as at a normal exit
    _last_signals()
    _flush()
    os._exit(_exit_status[0])


def _flush() -> None:
    """Flush stdout and stderr (os._exit does not)."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass


def _handle_caught() -> None:
    """A Python call: entering it, the interpreter runs the handlers of the signals caught so far."""


def _last_signals() -> None:
    """Block SIGINT and SIGTERM for the exit, and answer those that came in its last moments: one
    caught but not yet handled (the interpreter runs handlers only between its instructions, and
    os._exit is one), or one that arrived blocked. Without this, a signal in the exit's last
    microseconds was lost and the run exited 0 without its line (seen once in 30 moments)."""
    wanted = {signal.SIGINT, signal.SIGTERM}
    signal.pthread_sigmask(signal.SIG_BLOCK, wanted)
    try:
        _handle_caught()
        pending = signal.sigpending() & wanted
        if pending:
            _outside_command(int(min(pending)), None)
    except SystemExit as exc:  # before a command started: "stopped before a result"
        _exit_status[0] = int(exc.code)


if __name__ == "__main__":
    run()
