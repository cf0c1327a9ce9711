"""Family: the contract flow, traits, save/load and the answer journal."""

import json
import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.persistence import FamilyFileError


def triangle_family(**kwargs):
    """Three registered drawings: a square that moves; legal when its x-offset stays small."""
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    stick = np.array([[0, 2], [0.5, 2.5], [1, 2]], dtype=float)
    shifts = [(0, 0), (4, 0), (0, 4)]
    drawings = [
        sf.Drawing([sq + s, stick + s], closed=[True, False], style=[{"fill": "#cc8844"}, {"stroke": "#224488"}])
        for s in shifts
    ]
    kwargs.setdefault("strategy", "paper")  # asks every point: long sessions for these tests
    return sf.Family(drawings, **kwargs)


def oracle(d):
    return bool(d.points[:, 0].min() < 2.2)


def test_contract_flow():
    fam = triangle_family(oracle=oracle)
    q = fam.next_question()
    assert isinstance(q.id, int) and q.weights.shape == (3,) and isinstance(q.drawing, sf.Drawing)
    assert q.drawing.style == fam.drawings[0].style
    fam.answer(q.id, oracle(q.drawing))
    assert fam.answers == [(q.id, oracle(q.drawing))]
    fam.undo()
    assert fam.answers == []
    asked = fam.classify_with(budget=60)
    assert asked == 60 and len(fam.answers) == 60
    cx = fam.build()
    assert cx is fam.complex and cx.points.shape[1] == 3
    assert fam.agreement(oracle, n=2000) > 0.9
    d = fam.render(np.array([0.2, 0.3, 0.5]))
    assert np.allclose(
        d.points, 0.2 * fam.drawings[0].points + 0.3 * fam.drawings[1].points + 0.5 * fam.drawings[2].points
    )


def test_traits_signal_changes():
    fam = triangle_family()
    seen = []
    fam.observe(
        lambda ch: seen.append(ch["name"]),
        names=["version", "answers_version", "complex_version", "pending", "current"],
    )
    q = fam.next_question()
    fam.answer(q.id, True)
    assert "answers_version" in seen and "pending" in seen and "version" in seen
    fam.build()
    assert "complex_version" in seen
    fam.current = np.array([0.5, 0.5, 0.0])
    assert "current" in seen
    with pytest.raises(Exception, match="convex"):
        fam.current = np.array([0.7, 0.7, -0.4])


def test_same_id_twice_counts_once_and_unknown_id_errors():
    fam = triangle_family()
    q = fam.next_question()
    fam.answer(q.id, True)
    fam.answer(q.id, False)
    assert fam.answers == [(q.id, False)]
    with pytest.raises(KeyError, match="unknown question id"):
        fam.answer(999999, True)
    with pytest.raises(TypeError, match="unexpected keyword"):
        triangle_family(colour="red")


def test_default_strategy_is_adaptive_and_beats_the_paper_order_at_equal_budget():
    ex = sf.examples.load("islands")
    assert sf.Family(ex.drawings).strategy == "adaptive"
    scores = {}
    for strategy in ("adaptive", "paper"):
        fam = sf.Family(ex.drawings, strategy=strategy)
        fam.classify_with(ex.oracle, budget=120)
        scores[strategy] = fam.agreement(n=3000, batch=ex.oracle_batch)
    assert scores["adaptive"] > scores["paper"] + 0.02, scores


def test_unregistered_drawings_are_named():
    a = sf.Drawing([[[0, 0], [1, 0]]])
    b = sf.Drawing([[[0, 0], [1, 0], [2, 0]]])
    with pytest.raises(ValueError, match="drawing 1 is not registered"):
        sf.Family([a, b])


def test_save_load_restores_answers_complex_and_next_question(tmp_path):
    fam = triangle_family(seed=3)
    fam.classify_with(oracle, budget=25)
    fam.undo()
    path = fam.save(tmp_path / "fam.json")
    fam.classify_with(oracle, budget=7)  # journaled only
    loaded = sf.Family.load(path)
    assert loaded.answers == fam.answers
    assert loaded.next_question().id == fam.next_question().id
    assert loaded.build().simplices == fam.build().simplices
    assert loaded.drawings == fam.drawings
    raw = json.loads(path.read_text())
    assert raw["format"] == "sfwidgets.family" and raw["version"] == 1


@pytest.mark.parametrize(
    "edit,match",
    [
        (lambda r: r.update(version=99), "version"),
        (lambda r: r.pop("drawings"), "missing field 'drawings'"),
        (lambda r: r.update(n_events=r["n_events"] + 1), "n_events"),
        (lambda r: r["drawings"][1]["curves"][0].pop(), "not registered"),
        (lambda r: r.update(current=[0.9, 0.9, -0.8]), "outside the interpolation simplex"),
        (lambda r: r["events"].append([10**7, True]) or r.update(n_events=len(r["events"])), "does not exist"),
        (lambda r: r["drawings"][0]["curves"][0].__setitem__(0, [0, 0, 0]), "curve 0"),
    ],
)
def test_damaged_files_get_clear_errors(tmp_path, edit, match):
    fam = triangle_family()
    fam.classify_with(oracle, budget=5)
    path = fam.save(tmp_path / "fam.json")
    raw = json.loads(path.read_text())
    edit(raw)
    path.write_text(json.dumps(raw))
    with pytest.raises(FamilyFileError, match=match):
        sf.Family.load(path)


def test_kill_during_session_loses_no_answer(tmp_path):
    """A real kernel-like subprocess answering questions is SIGKILLed; loading restores all answers."""
    path = tmp_path / "fam.json"
    script = textwrap.dedent(f"""
        import sys, numpy as np
        sys.path.insert(0, {os.path.dirname(__file__)!r})
        from test_family import triangle_family, oracle
        fam = triangle_family(seed=1)
        fam.save({str(path)!r})
        while fam.pending is not None:
            q = fam.pending
            fam.answer(q.id, oracle(q.drawing))
            print(q.id, flush=True)
    """)
    rng = np.random.default_rng(0)
    for _trial in range(3):
        proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
        acknowledged = []
        target = int(rng.integers(5, 60))
        for line in proc.stdout:
            acknowledged.append(int(line))
            if len(acknowledged) >= target:
                break
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        loaded = sf.Family.load(path, read_only=True)  # a reader: the next trial's process takes the lock
        ids = [pid for pid, _ in loaded.answers]
        assert ids[: len(acknowledged)] == acknowledged  # every acknowledged answer survived
        reference = triangle_family(seed=1)
        for pid, legal in loaded.answers:
            reference.answer(pid, legal)
        assert loaded.next_question().id == reference.next_question().id


def test_default_sampling_prefers_full_dimensional_simplices():
    ex = sf.examples.load("hands")
    fam = sf.Family(ex.drawings)
    fam.classify_with(ex.oracle, budget=200)
    cx = fam.build()
    w = fam.sample(400, seed=3)
    assert cx.contains(w).all()
    simplex, _ = cx.locate(w)
    top = cx.sizes[simplex] == cx.sizes.max()
    assert top.mean() > 0.95
    # the paper's unscaled formula (density=1) lets isolated points win in weight space
    w1 = fam.sample(400, seed=3, density=1.0)
    assert cx.contains(w1).all()


# ---------------------------------------------------------------------- agreement and balanced accuracy
def test_score_labels_on_a_dominant_label():
    from sfwidgets.scores import score_labels

    truth = np.array([True] * 94 + [False] * 6)
    everything_legal = score_labels(np.ones(100, bool), truth)
    assert everything_legal.agreement == pytest.approx(0.94)
    assert everything_legal.balanced_accuracy == pytest.approx(0.5)  # agreement flatters, this does not
    assert (everything_legal.legal_recall, everything_legal.illegal_recall) == (1.0, 0.0)
    guess = np.array([True] * 90 + [False] * 4 + [False] * 3 + [True] * 3)
    s = score_labels(guess, truth)
    assert s.legal_recall == pytest.approx(90 / 94) and s.illegal_recall == pytest.approx(3 / 6)
    assert s.balanced_accuracy == pytest.approx((90 / 94 + 0.5) / 2) and (s.n_legal, s.n_illegal) == (94, 6)
    one_label = score_labels([True, False, True], [True, True, True])
    assert one_label.balanced_accuracy == pytest.approx(2 / 3) and np.isnan(one_label.illegal_recall)
    with pytest.raises(ValueError, match="3 predictions for 2 true labels"):
        score_labels([True, True, False], [True, False])


def test_family_scores_are_agreement_and_balanced_accuracy_on_the_same_weights():
    ex = sf.examples.load("figure5")
    fam = sf.Family(ex.drawings, strategy="paper", oracle=ex.oracle)
    fam.classify_with(budget=60)
    cx = fam.build()
    got = fam.scores(n=1500, seed=3, batch=ex.oracle_batch)
    w = np.random.default_rng(3).dirichlet(np.ones(5), size=1500)
    inside, truth = cx.contains(w), ex.oracle_batch(ex.blend(w))
    assert got.agreement == pytest.approx(np.mean(inside == truth))
    recalls = (np.mean(inside[truth]), np.mean(~inside[~truth]))
    assert got.balanced_accuracy == pytest.approx(np.mean(recalls))
    assert got.agreement != pytest.approx(
        got.balanced_accuracy, abs=1e-3
    )  # they differ here: the check means something
    assert fam.agreement(n=1500, seed=3, batch=ex.oracle_batch) == got.agreement
    assert fam.balanced_accuracy(n=1500, seed=3, batch=ex.oracle_batch) == got.balanced_accuracy
    # the scalar oracle (the family's own) gives the same scores
    assert fam.scores(n=200, seed=4) == fam.scores(n=200, seed=4, batch=ex.oracle_batch)
