# SPDX-License-Identifier: GPL-3.0-or-later
"""reporting.py: how every operator reports a failure (no bpy needed)."""
import pytest

from pencilvox.reporting import OperatorFailure, fail_on, reports_failure


class FakeOperator:
    def __init__(self):
        self.reports = []

    def report(self, level, message):
        self.reports.append((level, message))

    @reports_failure
    def execute(self, context):
        with fail_on(KeyError, ValueError, message=lambda exc: "bad: %s" % exc):
            if context == "value":
                raise ValueError("no number")
        if context == "fail":
            raise OperatorFailure("said so")
        if context == "type":
            raise TypeError("a bug")
        return {'FINISHED'}

    @reports_failure
    def invoke(self, context, event):
        with fail_on(ValueError):
            raise ValueError(event)


def test_success_reports_nothing():
    op = FakeOperator()
    assert op.execute("ok") == {'FINISHED'}
    assert op.reports == []


def test_listed_error_in_the_block_is_reported_and_cancels():
    op = FakeOperator()
    assert op.execute("value") == {'CANCELLED'}
    assert op.reports == [({'ERROR'}, "bad: no number")]


def test_operator_failure_without_an_exception():
    op = FakeOperator()
    assert op.execute("fail") == {'CANCELLED'}
    assert op.reports == [({'ERROR'}, "said so")]


def test_other_errors_are_not_caught():
    op = FakeOperator()
    with pytest.raises(TypeError):
        op.execute("type")
    assert op.reports == []


def test_invoke_keeps_its_three_arguments():
    # Blender checks the number of an operator method's arguments (co_argcount).
    assert FakeOperator.execute.__code__.co_argcount == 2
    assert FakeOperator.invoke.__code__.co_argcount == 3
    op = FakeOperator()
    assert op.invoke(None, "the event") == {'CANCELLED'}
    assert op.reports == [({'ERROR'}, "the event")]
