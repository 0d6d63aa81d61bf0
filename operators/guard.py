"""How every operator that changes the file fails: reported, and with the file as it was."""

import functools

from ..gait_analogy.errors import GaitAnalogyError


def all_or_nothing(execute):
    """Wrap an operator's ``execute(self, context)``.

    A :class:`GaitAnalogyError` becomes an error report and ``{"CANCELLED"}``. Whenever the
    call does not finish (that error, a cancel, or any other exception, which is raised on)
    what it added to the file is removed and the scene's frame rate and range are set back
    (:mod:`scene.rollback`), so the user's scene is left as it was.
    """

    @functools.wraps(execute)
    def run(self, context):
        from ..scene.rollback import Snapshot

        before = Snapshot(context.scene)
        try:
            result = execute(self, context)
        except GaitAnalogyError as error:
            before.restore()
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        except BaseException:
            before.restore()
            raise
        if "FINISHED" not in result:
            before.restore()
        return result

    return run
