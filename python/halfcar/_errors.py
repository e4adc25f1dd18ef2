"""The two kinds of failure a halfcar call reports (the CLI's exit codes 2 and 3), and the
warnings of a run that ended but whose result is not what was asked for (exit code 5)."""


class SpecError(ValueError):
    """Bad input: a malformed or out-of-range spec, a missing or unreadable file, a bad CSV.

    ``str(error)`` is the line the CLI prints after ``halfcar <command>: error:`` (exit code 2),
    e.g. ``/vehicle/front/damping: -5 is not allowed (expected a number >= 0)``.

    ``path`` is the JSON Pointer of the offending value (``"/vehicle/front/damping"``), the
    one the message starts with; ``""`` when the document itself is wrong (a message starting
    ``/: ``); None when the message names something else first: a file (``spec.json: cannot
    open file ...``, ``fit.json#/bouc_wen/n: ...`` inside a ``from_fit`` result,
    ``loop.csv:3:4: ...``) or an option such as ``--out``.
    """

    def __init__(self, message, path=None):
        super().__init__(message)
        self.path = path

    def __reduce__(self):
        return type(self), (str(self), self.path)


class SolverError(RuntimeError):
    """A numerical method could not deliver (the CLI's exit code 3): no stabilizing Riccati
    solution, an unstable closed loop, a fixed point that did not converge, a diverging
    simulation, a fit without any finite start. ``str(error)`` says what failed and with which
    residual, as the CLI's ``halfcar <command>: solver failed:`` line does."""



class InfeasibleStudyWarning(UserWarning):
    """A study ran to its end without a design meeting its constraints: ``halfcar run``'s exit
    code 5. run_study issues it with the CLI's line (the least violation and where);
    ``StudyResult.feasible`` is then False, and ``best_design`` is the least infeasible design,
    marked ``"feasible": False``."""
