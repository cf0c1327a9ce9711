"""`Family(surrogate=..., fill=...)`: the state's embeddings and mesh fill, saved and restored."""

import json

import numpy as np
import pytest
from shapely.geometry import LineString

import sfwidgets as sf
from sfwidgets.authoring.metric import DRAWINGS_MIX, drawing_embedding
from sfwidgets.persistence import FamilyFileError


def drawings(n: int = 3):
    """n registered drawings of one open curve of 6 points, each a different bend."""
    x = np.linspace(0.0, 5.0, 6)
    return [sf.Drawing([np.c_[x, np.sin(x * (k + 1) / 3.0) * (k + 1)]], closed=[False]) for k in range(n)]


def bend_rule(d: sf.Drawing) -> bool:
    return bool(d.points[3, 1] < 0.8)


def test_the_option_sets_the_states_embeddings_and_fill():
    ds = drawings()
    plain = sf.Family(ds)
    assert plain.surrogate == "simplex" and plain.fill is False
    assert plain._state.bases == [None] and plain._state.fill is False
    metric = drawing_embedding(plain.example_points, DRAWINGS_MIX)
    fam = sf.Family(ds, surrogate="drawings", fill=True)
    assert len(fam._state.bases) == 1 and np.allclose(fam._state.bases[0], metric)
    assert fam._state.fill is True
    auto = sf.Family(ds, surrogate="auto")
    assert auto._state.bases[0] is None and np.allclose(auto._state.bases[1], metric)
    # the metric changes the surrogate, so the questions asked
    asked = {}
    for kind in ("simplex", "drawings"):
        f = sf.Family(drawings(), surrogate=kind)
        f.classify_with(bend_rule, budget=14)
        asked[kind] = [pid for pid, _ in f.answers]
    assert asked["simplex"] != asked["drawings"]


def test_bad_values_are_refused_naming_the_accepted_ones():
    with pytest.raises(
        KeyError, match=r"surrogate 'metric' is not one of: 'auto', 'auto\+contacts', 'contacts', 'drawings', 'simplex'"
    ):
        sf.Family(drawings(), surrogate="metric")
    with pytest.raises(TypeError, match="surrogate must be a str"):
        sf.Family(drawings(), surrogate=None)
    with pytest.raises(TypeError, match="fill must be True or False"):
        sf.Family(drawings(), fill="yes")


def test_round_trip_and_old_files(tmp_path):
    fam = sf.Family(drawings(), surrogate="auto", fill=True)
    fam.classify_with(bend_rule, budget=6)
    path = fam.save(tmp_path / "f.json")
    fam.close()
    back = sf.Family.load(path)
    assert (back.surrogate, back.fill) == ("auto", True)
    assert len(back._state.bases) == 2 and np.allclose(back._state.bases[1], fam._state.bases[1])
    assert back.answers == fam.answers and back.pending.id == fam.pending.id
    back.close()
    # a file from before the option: no field, today's behaviour (the regular simplex, no fill)
    raw = json.loads(path.read_text())
    assert (raw["surrogate"], raw["fill"]) == ("auto", True)
    del raw["surrogate"], raw["fill"]
    old = tmp_path / "old.json"
    old.write_text(json.dumps(raw))
    loaded = sf.Family.load(old)
    assert (loaded.surrogate, loaded.fill) == ("simplex", False) and loaded._state.bases == [None]
    loaded.close()
    for field, value, message in (
        ("surrogate", "bogus", r"unknown surrogate 'bogus'; expected one of simplex, drawings, auto"),
        ("fill", 1, "field 'fill' should be true or false, got 1"),
    ):
        bad = tmp_path / f"bad_{field}.json"
        bad.write_text(json.dumps({**raw, field: value}))
        with pytest.raises(FamilyFileError, match=message):
            sf.Family.load(bad, read_only=True)


def test_fill_fills_the_built_mesh_with_the_same_answers():
    """4 drawings: the filled build has more leaves near the boundary, under the leaf budget."""
    from sfwidgets.authoring.questions import MAX_LEAVES

    ex = sf.examples.load("flowers")
    filled = sf.Family(ex.drawings, fill=True)
    filled.classify_with(ex.oracle, budget=12)
    plain = sf.Family(ex.drawings)
    plain.replay([{"op": "answer", "id": pid, "legal": legal} for pid, legal in filled.answers])
    assert plain.pending.id == filled.pending.id  # the fill does not change the questions
    big, small = filled.build(), plain.build()
    leaves = [len(f._state.refined_mesh(MAX_LEAVES[4])[0].leaves) for f in (filled, plain)]
    assert leaves[1] < 0.8 * MAX_LEAVES[4] < leaves[0] <= MAX_LEAVES[4]
    assert len(big) > len(small)


def crossing_drawings():
    """3 drawings of two strokes; in the third the second stroke crosses the first."""
    a = np.c_[np.linspace(0.0, 4.0, 5), np.zeros(5)]
    return [
        sf.Drawing([a, np.c_[np.full(4, x), np.linspace(y, y + 2.0, 4)]], closed=[False, False])
        for x, y in ((1.0, 1.0), (3.0, 0.5), (2.0, -1.0))
    ]


def strokes_apart(d: sf.Drawing) -> bool:
    return not LineString(d.curves[0]).intersects(LineString(d.curves[1]))


def test_contacts_option_bases_questions_and_round_trip(tmp_path):
    from sfwidgets.authoring.contacts import CONTACT_AMPLITUDES, ContactEmbedding

    fam = sf.Family(crossing_drawings(), surrogate="contacts")
    bases = fam._state.bases
    assert all(isinstance(b, ContactEmbedding) for b in bases)
    assert [b.amplitude for b in bases] == list(CONTACT_AMPLITUDES)
    assert bases[0].features is bases[-1].features and bases[0].features.names == [(0, 1)]
    both = sf.Family(crossing_drawings(), surrogate="auto+contacts")._state.bases
    assert both[0] is None and np.allclose(both[1], drawing_embedding(fam.example_points, DRAWINGS_MIX))
    assert [type(b) for b in both[2:]] == [ContactEmbedding] * len(CONTACT_AMPLITUDES)
    fam.classify_with(strokes_apart, budget=8)
    plain = sf.Family(crossing_drawings())
    plain.classify_with(strokes_apart, budget=8)
    assert fam.answers != plain.answers  # the features change the surrogate, so the questions
    path = fam.save(tmp_path / "c.json")
    back = sf.Family.load(path)
    assert back.surrogate == "contacts" and [b.amplitude for b in back._state.bases] == list(CONTACT_AMPLITUDES)
    assert back.answers == fam.answers and back.pending.id == fam.pending.id
    w = np.random.default_rng(0).dirichlet(np.ones(3), 50)
    assert np.allclose(back._state.surrogate().mean(w), fam._state.surrogate().mean(w))
    back.close()
    fam.close()
