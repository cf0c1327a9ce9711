"""TugCanvas: drag any point of the current drawing; the drawing follows inside the family.

The tug step runs in the browser (``js/tug_math.js``) so the drawing follows the pointer
within a display frame. Python sends the geometry once per build as binary buffers
(``ImageSpace.tug_arrays``) and stays the reference: the browser sends the new weights
(``weights`` trait, at most once per animation frame and once more on pointer-up), Python
checks them (inside the complex, else projected with a warning) and makes them the family's
current point, which every other widget follows. The echo (``current`` trait) carries the
sequence number of the update it answers, so tests and the JS know when Python has caught up.

Composites work on the whole drawing. A UnionFamily has one complex over all its drawings
(and one ImageSpace), so it is tugged like a Family. A ProductFamily sends one geometry per
factor (``geometry["factors"]``, each with the whole-drawing point of every part point) and
the owner count of every whole point: the browser tugs the factor(s) owning the dragged
point (a shared point: every owner, as ``ProductFamily.tug(shared="all")``), draws shared
points at their owners' mean, and sends the concatenated weights; Python checks every
part's weights inside that part's complex.
"""

from __future__ import annotations

import anywidget
import numpy as np
import traitlets

from . import _assets
from ._base import (
    FamilyLink,
    GuardsViewState,
    HandlesMessages,
    OpensWithFullState,
    as_weights,
    check_family,
    check_kwargs,
    checked_int,
    log,
    refuse_or_keep,
    topology,
)
from .parts_words import Parts
from .serialize import array_from_json, array_to_json
from .snapshot import StaticSnapshot, drawing_figure

#: how far (in weight space) browser weights may leave the complex before Python projects them
INSIDE_TOL = 1e-7
#: the canvas side in pixels
MIN_SIZE, MAX_SIZE = 100, 4000


class TugCanvas(OpensWithFullState, GuardsViewState, HandlesMessages, StaticSnapshot, anywidget.AnyWidget):
    """The family's current drawing; press near a point of any curve and drag it.

    Buttons: Sample (a random legal drawing), Morph (to a sampled drawing or an example, with a
    scrubber and play/pause), Reset (to an example). The stage shows when a tug is held back by
    the family's boundary.
    """

    _esm = _assets.esm("tug_canvas.js")
    _css = _assets.css()
    _view_writable = ("weights",)
    _message_types = ("sample", "reset", "morph")

    topology = traitlets.Dict().tag(sync=True)
    examples = traitlets.List().tag(sync=True)
    names = traitlets.List().tag(sync=True)
    geometry = traitlets.Dict(allow_none=True, default_value=None).tag(sync=True)
    current = traitlets.Dict().tag(sync=True)
    weights = traitlets.Dict().tag(sync=True)
    morph_path = traitlets.Dict(allow_none=True, default_value=None).tag(sync=True)
    ghosts = traitlets.Bool(True).tag(sync=True)
    status = traitlets.Unicode("").tag(sync=True)
    size = traitlets.Int(480).tag(sync=True)
    #: per example: can a legal morph reach it from the current drawing (None: not built)
    reachable = traitlets.List().tag(sync=True)
    #: the parts of the legal region in words ('' when it is one part)
    parts_text = traitlets.Unicode("").tag(sync=True)

    def __init__(self, family, ghosts: bool = True, size: int = 480, morph_steps: int = 60, **kwargs):
        check_kwargs("TugCanvas", kwargs, ("family", "ghosts", "size", "morph_steps"))
        check_family("TugCanvas", family)
        checked_int(size, MIN_SIZE, MAX_SIZE, "size (pixels)")
        if not isinstance(morph_steps, (int, np.integer)) or morph_steps < 2:
            raise ValueError(f"morph_steps must be an integer >= 2, got {morph_steps!r}")
        super().__init__(**kwargs)
        self._family = family
        self._echo_seq = 0
        self._in_seq: int | None = None
        self._sample_seed = 0
        self._parts = None  # Parts of the current complex (examples' parts), made on first use
        self.morph_steps = int(morph_steps)
        self.ghosts = bool(ghosts)
        self.size = int(size)
        self._n = int(family.n_weights)
        self._example_configs = np.asarray(family.example_configurations(), dtype=np.float64)
        drawings = family.render_drawings(self._example_configs)
        self.names = family.example_labels()
        self.topology = topology(family.template)
        self.examples = [array_to_json(d.points) for d in drawings]
        self._link = FamilyLink(family, self._on_family, ("complex_version", "current"))
        # a part built on its own (not through the product) sends its new geometry too
        self._part_links = [
            FamilyLink(part, self._on_part_built, ("complex_version",)) for part in family.factor_families
        ]
        self._listen()
        self._send_geometry()
        self._send_current()
        self._open_comm()

    def _snapshot(self):
        return drawing_figure(self._family.render(self._family.current), "current drawing")

    @property
    def family(self):
        """The family (or union, or product) the canvas drags in."""
        return self._family

    @traitlets.validate("size")
    def _validate_size(self, proposal):
        n = proposal["value"]
        try:
            return checked_int(n, MIN_SIZE, MAX_SIZE, "size (pixels)")
        except ValueError as e:
            return refuse_or_keep(self, "size", n, str(e))

    # ------------------------------------------------------------------ the model's shape
    def _built(self) -> bool:
        """Is there a nonempty complex (every part's, for a product) to tug in."""
        return bool(self._family.ready)

    def _outside(self, w: np.ndarray, tol: float = INSIDE_TOL) -> list[int]:
        """The pieces of w (a product's parts; a family's one) outside their complex; [] when inside."""
        return self._family.outside_parts(w, tol)

    def _nearest_inside(self, w: np.ndarray, outside: list[int]) -> np.ndarray:
        """w with the pieces outside their complexes replaced by their closest legal drawings."""
        return self._family.nearest_inside(w, outside)

    @staticmethod
    def _space_geometry(space) -> dict:
        arr = space.tug_arrays()
        return {
            "nD": int(arr["nD"]),
            "nMax": int(arr["nMax"]),
            "nPoints": int(arr["nPoints"]),
            "nVertices": len(space.mesh.points),
            "nSimplices": len(space.mesh.simplex_array),
            "linear": bool(space.linear),
            "points": array_to_json(np.asarray(arr["points"], dtype=np.float64)),
            "simplices": array_to_json(np.asarray(arr["simplices"], dtype=np.int32)),
            "basis": None if arr["basis"] is None else array_to_json(np.asarray(arr["basis"], dtype=np.float64)),
            "coords": None if arr["coords"] is None else array_to_json(np.asarray(arr["coords"], dtype=np.float64)),
            "rendering": _rendering_geometry(arr.get("rendering")),
        }

    # ------------------------------------------------------------------ kernel -> browser
    def _send_geometry(self) -> None:
        fam = self._family
        if not self._built():
            self.geometry = None
            self.status = "Build the family (Build in the carousel) to tug, sample and morph."
            return
        tug_factors = fam.tug_factors()
        if len(tug_factors) == 1 and tug_factors[0].whole_of is None:  # one complex over the whole drawing
            self.geometry = {"version": int(fam.complex_version), **self._space_geometry(tug_factors[0].space)}
        else:  # one complex per factor (a product's parts): the browser tugs the owners of a point
            factors = []
            for f in tug_factors:
                g = self._space_geometry(f.space)
                g["offset"] = int(f.offset)
                g["wholeOf"] = array_to_json(np.asarray(f.whole_of, dtype=np.int32))
                factors.append(g)
            self.geometry = {
                "version": int(fam.complex_version),
                "nD": int(fam.n_weights),
                "nPoints": int(fam.template.n_points),
                "linear": all(f["linear"] for f in factors),
                "factors": factors,
                "nOwners": array_to_json(np.asarray(fam.owner_counts, dtype=np.int32)),
            }
        self.status = ""

    def _send_current(self, blocked: bool = False) -> None:
        fam = self._family
        w = np.asarray(fam.current, dtype=np.float64)
        self.current = {
            "weights": array_to_json(w),
            "points": array_to_json(fam.render(w).points),
            "seq": int(self._echo_seq),
            "blocked": bool(blocked),
        }
        self._send_reachable(w)

    def parts(self) -> Parts | None:
        """The parts of the legal region and the part of every example (None: a product, whose
        parts have their own complexes, or not built)."""
        if self._family.complex is None or not self._built():
            return None
        if self._parts is None:
            W = np.array([self._example_weights(i) for i in range(len(self._example_configs))])
            self._parts = Parts(self._family.complex, W, self.names)
        return self._parts

    def _part_of(self, w) -> int:
        return int(self._family.complex.parts_of(np.asarray(w, dtype=np.float64)[None], tol=1e-7)[0])

    def _send_reachable(self, w) -> None:
        parts = self.parts()
        if parts is None:
            self.reachable, self.parts_text = [], ""
            return
        here = self._part_of(w)
        self.reachable = [bool(here >= 0 and p == here) for p in parts.of_example.tolist()]
        self.parts_text = parts.summary()

    def _on_part_built(self, change) -> None:
        if not self._family.building:  # the product's own build sends once, after
            self._on_family(change)

    def _on_family(self, change) -> None:
        try:
            if change["name"] == "complex_version":
                self.morph_path = None
                self._parts = None
                self._send_geometry()
            if self._in_seq is not None:
                self._echo_seq = self._in_seq
            self._send_current()
        except Exception as e:  # noqa: BLE001 - never break the other widgets' updates
            log.warning("TugCanvas: update after %s failed: %s", change["name"], e)

    # ------------------------------------------------------------------ browser -> kernel
    @traitlets.observe("weights")
    def _on_weights(self, change) -> None:
        value = change["new"] or {}
        seq = value.get("seq")
        try:
            if not isinstance(seq, int) or isinstance(seq, bool):
                raise ValueError(f"weights update without an int seq: {sorted(value)}")
            w = as_weights(array_from_json(value.get("weights")), self._n, "weights from the browser")
            self.apply_weights(w, seq, blocked=bool(value.get("blocked", False)))
        except Exception as e:  # noqa: BLE001 - a bad update is dropped, never a crash
            log.warning("TugCanvas: ignoring a weights update: %s", e)
            if isinstance(seq, int) and not isinstance(seq, bool):
                self._echo_seq = max(self._echo_seq, seq)
                self._send_current()

    def apply_weights(self, w, seq: int, blocked: bool = False) -> np.ndarray:
        """Check browser weights and make them current; always echoes ``seq`` back.

        A product's weights are the parts' concatenated; each part is checked on its own."""
        fam = self._family
        w = fam.convex_configuration(as_weights(w, self._n, fam.weights_word))
        outside = self._outside(w)
        if outside:
            what = fam.outside_words(outside)
            log.warning("TugCanvas: browser weights %s are outside %s; projecting them", np.round(w, 6).tolist(), what)
            w = self._nearest_inside(w, outside)
        self._in_seq = int(seq)
        try:
            fam.current = w
        finally:
            self._in_seq = None
        if self.current.get("seq") != seq or self.current.get("blocked") != blocked:
            self._echo_seq = int(seq)
            self._send_current(blocked=blocked)
        return w

    def _dispatch(self, kind: str, content: dict) -> None:
        if kind == "sample":
            self.sample()
        elif kind == "reset":
            i = content.get("index")
            n_ex = len(self._example_configs)
            if isinstance(i, bool) or not isinstance(i, int) or not 0 <= i < n_ex:
                log.warning("TugCanvas: ignoring reset to example %r (the family has %d)", i, n_ex)
                return
            self.reset(i)
        elif kind == "morph":
            to = content.get("to", "sample")
            if to != "sample" and (
                isinstance(to, bool) or not isinstance(to, int) or not 0 <= to < len(self._example_configs)
            ):
                log.warning("TugCanvas: ignoring morph to %r", to)
                return
            self.morph(to)

    # ------------------------------------------------------------------ the buttons
    def _need_complex(self) -> bool:
        if not self._built():
            self.status = "Build the family first: there is no legal region yet."
            return False
        return True

    def sample(self) -> np.ndarray | None:
        """Make a random legal drawing current (what "Sample" does)."""
        if not self._need_complex():
            return None
        self._sample_seed += 1
        w = self._family.sample(1, seed=self._sample_seed)[0]
        self._family.current = w
        self.status = ""
        return w

    def _example_weights(self, i: int) -> np.ndarray:
        """Example i's weights (a product: every part at its example i), or its closest legal drawing."""
        w = self._example_configs[i].copy()
        outside = self._outside(w, tol=1e-9)
        return self._nearest_inside(w, outside) if outside else w

    def reset(self, i: int) -> np.ndarray:
        """Make example ``i`` current (its closest legal drawing if it is outside the family)."""
        w = self._example_weights(i)
        self._family.current = w
        self.status = ""
        return w

    def morph(self, to="sample") -> np.ndarray | None:
        """Compute a morph from the current drawing to a sampled one or example ``to``; the browser plays it."""
        if not self._need_complex():
            return None
        fam = self._family
        parts = self.parts()
        here = self._part_of(fam.current) if parts is not None else None
        if to == "sample":
            # A random legal drawing that a legal morph reaches: one in the current drawing's part.
            self._sample_seed += 1
            targets = fam.sample(64, seed=self._sample_seed)
            if parts is not None:
                targets = targets[fam.complex.parts_of(targets, tol=1e-7) == here]
            if not len(targets):
                raise ValueError(
                    "No legal morph starts here: the current drawing is "
                    f"{parts.label(here) if parts is not None else 'cut off'}, with no other "
                    "legal drawing joined to it. Reset to an example first."
                )
            W = np.asarray(fam.morph(fam.current, targets[0], steps=self.morph_steps), dtype=np.float64)
        else:
            goal = self._example_weights(int(to))
            if parts is not None and parts.of_example[int(to)] != here:
                raise ValueError(parts.no_morph(here, int(parts.of_example[int(to)]), self.names[int(to)]))
            W = np.asarray(fam.morph(fam.current, goal, steps=self.morph_steps), dtype=np.float64)
        pts = fam.render_batch(W).astype(np.float32)
        self.morph_path = {
            "weights": array_to_json(W),
            "points": array_to_json(pts),
            "steps": int(len(W)),
            "version": int(fam.complex_version),
        }
        self.status = ""
        return W

    def close(self) -> None:
        """Close the widget and stop following its family."""
        for link in [getattr(self, "_link", None)] + list(getattr(self, "_part_links", [])):
            if link is not None:
                link.unlink()
        super().close()


def _rendering_geometry(spec) -> dict | None:
    """A nonlinear map for js/intrinsic_map.js: name, topology and the (n_d, n_params) example
    parameters as a binary buffer (None for a linear map, whose basis are the example images)."""
    if spec is None:
        return None
    return {
        "name": spec["name"],
        "counts": list(spec["counts"]),
        "closed": list(spec["closed"]),
        "params": array_to_json(np.asarray(spec["params"], dtype=np.float64)),
    }
