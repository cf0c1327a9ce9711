"""js/carousel.js's progress text, run under node (no browser needed)."""

import pytest

from node_tests import node_missing, run_node_tests


@pytest.mark.skipif(node_missing(), reason="node is not installed (bootstrap installs it)")
def test_carousel_progress_text_under_node():
    run = run_node_tests("carousel_progress.test.mjs")
    assert run.returncode == 0 and not run.failed and not run.skipped, run.explain()
    assert len(run.passed) == 2, run.explain()
