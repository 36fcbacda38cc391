# SPDX-License-Identifier: GPL-3.0-or-later
"""How an operator reports a failure, the same way in every operator:

    @reports_failure
    def execute(self, context):
        with fail_on(CanvasFileError, ValueError):
            ob, info = volumes.import_canvas(self.filepath)
        ...

In the ``with fail_on(...)`` block an exception of the given types becomes
an OperatorFailure whose message is ``message(exc)`` (default ``str(exc)``);
``raise OperatorFailure(text)`` fails without one.  The decorated execute()
or invoke() reports it ({'ERROR'}, the message) and returns {'CANCELLED'}.
Other exceptions, and those raised outside the blocks, are not caught: a bug
still shows its traceback.  No bpy here (addon/tests/test_reporting.py).
"""
import contextlib
import functools


class OperatorFailure(Exception):
    """Ends an operator: its message is reported as an error and the operator
    returns {'CANCELLED'} (through ``reports_failure``)."""


@contextlib.contextmanager
def fail_on(*errors, message=str):
    """Turn ``errors`` raised in the block into OperatorFailure(message(exc))."""
    try:
        yield
    except errors as exc:
        raise OperatorFailure(message(exc)) from exc


def _failed(op, exc):
    op.report({'ERROR'}, str(exc))
    return {'CANCELLED'}


def reports_failure(method):
    """Decorator of an operator's ``execute(self, context)`` or ``invoke(self,
    context, event)``: an OperatorFailure is reported and cancels the operator.
    The wrapper keeps the method's arguments: Blender checks their number."""
    if method.__code__.co_argcount == 3:
        @functools.wraps(method)
        def invoke(self, context, event):
            try:
                return method(self, context, event)
            except OperatorFailure as exc:
                return _failed(self, exc)
        return invoke

    @functools.wraps(method)
    def execute(self, context):
        try:
            return method(self, context)
        except OperatorFailure as exc:
            return _failed(self, exc)
    return execute
