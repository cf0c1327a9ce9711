"""Match automatically in the import tools: ImportPanel's message and CorrespondenceEditor(automatic=True)."""

from __future__ import annotations

import numpy as np
import pytest

import sfwidgets as sf
from sfwidgets.geometry.correspondence.truth import score, scramble
from sfwidgets.importing.automatic import match_automatically
from sfwidgets.importing.report import ImportSessionError


@pytest.fixture(scope="module")
def scrambled():
    ex = sf.examples.load("flowers")
    rng = np.random.default_rng(11)
    return [scramble(d, rng, turn_degrees=20) for d in ex.drawings[:3]]


def test_panel_message_arranges_the_session_and_places_anchors(scrambled):
    panel = sf.ImportPanel(files=[s.drawing.to_svg() for s in scrambled])
    session = panel.session
    assert not session.report().ok  # curves in any order: not registrable as they come
    panel.view._on_msg(panel.view, {"type": "auto_match", "seq": 4}, [])
    c = panel.correspondence_found
    assert panel.view.seq == 4 and panel.view.status.startswith("Matched 8 curves across 3 drawings")
    for k in range(3):
        assert session.order(k) == c.curve_map[k]
        assert [session.flipped(k)[b] for b in c.curve_map[k]] == c.reversed[k]
    assert len(session.anchors) == len(c.anchors) > 0
    assert session.report().ok
    registered = session.registered()
    sf.geometry.check_registered(registered)
    # what the panel's registration gives is close to the correspondence's own drawings
    spread = np.ptp(c.drawings[0].points, axis=0).max()
    for a, b in zip(registered, c.drawings):
        assert a.counts == b.counts
        assert np.median(np.linalg.norm(a.points - b.points, axis=1)) < 0.03 * spread
    # the file drawings are the scrambled ones (through SVG): the truth is recovered
    sc = score(c, scrambled)
    assert sc.right == sc.total
    cards = panel.view.cards
    assert all("unsure" in card for card in cards)


def test_manual_tools_work_on_top_of_the_proposal(scrambled):
    panel = sf.ImportPanel(files=[s.drawing.to_svg() for s in scrambled])
    panel.match_automatically()
    session = panel.session
    b = session.order(1)[0]
    before = session.flipped(1)[b]
    panel.view._on_msg(panel.view, {"type": "flip", "uid": session.uid(1), "curve": b, "seq": 5}, [])
    assert session.flipped(1)[b] != before
    panel.view._on_msg(panel.view, {"type": "leave_out", "uid": session.uid(2), "curve": session.order(2)[-1]}, [])
    assert len(session.order(2)) == len(session.order(0)) - 1
    assert not session.report().ok  # now the counts differ, and the report says so


def test_unsure_curves_are_marked_on_their_file_curves(scrambled, monkeypatch):
    import sfwidgets.geometry.correspondence.result as result

    monkeypatch.setattr(result, "LOW_CONFIDENCE", 1.01)  # every curve below it: all are marked
    panel = sf.ImportPanel(files=[s.drawing.to_svg() for s in scrambled])
    c = panel.match_automatically()
    assert c.low_confidence == list(range(len(c.counts)))
    for k, card in enumerate(panel.view.cards):
        assert card["unsure"] == sorted(c.curve_map[k])
    assert "Unsure about curve 0" in c.report


def test_editor_starts_from_the_proposed_anchors(scrambled):
    drawings = [s.drawing for s in scrambled]
    editor = sf.CorrespondenceEditor(drawings, automatic=True)
    c = editor.correspondence_found
    assert len(editor.anchors) == len(c.anchors) > 0
    assert editor.session.report().ok
    plain = sf.CorrespondenceEditor(drawings)
    assert plain.correspondence_found is None and plain.anchors == []
    with pytest.raises(TypeError, match="automatic must be True or False"):
        sf.CorrespondenceEditor(drawings, automatic="yes")


def test_unreadable_drawing_is_named():
    session = sf.ImportSession()
    session.add_file("<svg", name="broken.svg")
    session.add_file(sf.examples.load("hands").drawings[0].to_svg(), name="ok.svg")
    with pytest.raises(sf.importing.ImportSessionError, match="broken.svg. could not be read"):
        match_automatically(session)


def _direction_notes(session, drawing=None):
    rep = session.report().drawings
    ks = range(len(rep)) if drawing is None else [drawing]
    return [i.text for k in ks for i in rep[k] if "run the other way" in i.text]


@pytest.fixture(scope="module")
def scrambled_figure():
    """Three figures, curves scrambled: every curve is matched right, yet the bounding-box heuristic
    thinks three of them run the other way (their limbs swing)."""
    ex = sf.examples.load("figure")
    rng = np.random.default_rng(0)
    return [scramble(d, rng, turn_degrees=20) for d in ex.drawings[:3]]


def _by_hand(session):
    """A session of the same drawings arranged as ``session`` is (order and flips), without Match automatically."""
    plain = sf.ImportSession(drawings=[session.source_drawing(k) for k in range(len(session))])
    for k in range(len(session)):
        plain.set_order(k, session.order(k))
        for b, f in enumerate(session.flipped(k)):
            plain.flip(k, b, f)
    return plain


def test_orientation_notes_do_not_contradict_match_automatically(scrambled_figure):
    session = sf.ImportSession(drawings=[s.drawing for s in scrambled_figure])
    c = match_automatically(session)
    sc = score(c, scrambled_figure)
    assert sc.right == sc.total  # the match set every direction right ...
    assert _direction_notes(session) == []  # ... so no note says to flip one
    # the same arrangement made by hand (no Match automatically) keeps today's heuristic notes
    assert len(_direction_notes(_by_hand(session))) == 3


def _agreed_open_position(session, k):
    """A position of drawing k with an open curve the heuristic agrees with: flipped by hand, its ends
    swap and its note appears."""
    doubted = " ".join(_direction_notes(_by_hand(session), k))
    closed = session.source_drawing(k).closed
    return next(p for p, b in enumerate(session.order(k)) if not closed[b] and f"Curve {p + 1} " not in doubted)


def test_a_curve_flipped_by_hand_after_the_match_gets_its_note_back(scrambled_figure):
    session = sf.ImportSession(drawings=[s.drawing for s in scrambled_figure])
    match_automatically(session)
    k, order = 1, session.order(1)
    p = _agreed_open_position(session, k)
    session.flip(k, order[p])
    assert _direction_notes(session, k) == [
        f"Curve {p + 1} seems to run the other way than in \u201cdrawing 1\u201d: flip it if so."
    ]
    session.flip(k, order[p])  # flipped back: the match's direction again, and silence
    assert _direction_notes(session, k) == []


def test_a_saved_session_keeps_what_the_match_set(scrambled_figure):
    session = sf.ImportSession(drawings=[s.drawing for s in scrambled_figure])
    match_automatically(session)
    data = session.to_dict()
    assert all(len(item["matched"]) == 6 for item in data["sources"])
    assert _direction_notes(sf.ImportSession.from_dict(data)) == []
    for item in data["sources"]:  # a file written before the key existed reads as a manual import
        del item["matched"]
    assert len(_direction_notes(sf.ImportSession.from_dict(data))) == 3
    p = _agreed_open_position(session, 1)
    session.flip(1, session.order(1)[p])  # by hand, after the match: saved as such, its note comes back
    assert _direction_notes(sf.ImportSession.from_dict(session.to_dict()), 1) == _direction_notes(session, 1) != []
    data["sources"][1]["matched"] = [[0, 0, "yes", 0]]
    with pytest.raises(ImportSessionError, match="matched should list"):
        sf.ImportSession.from_dict(data)
