"""What swirl's Python tools share: the processes of a run (procs), a run directory (runs), and how a tool fails on
bad input (fail). The tools themselves are the modules launch, soak, plot, report and replay; scripts/ has a
command for each."""
import sys


def fail(tool, message):
    """Prints `tool: error: message` and exits with status 2 (bad input)."""
    print(f"{tool}: error: {message}", file=sys.stderr)
    sys.exit(2)
