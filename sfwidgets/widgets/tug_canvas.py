"""TugCanvas: drag any point of the current drawing; the drawing follows inside the family.

The tug step runs in the browser (``js/tug_math.js``) so the drawing follows the pointer
within a display frame. Python sends the geometry once per build as binary buffers
(``ImageSpace.tug_arrays``) and stays the reference: the browser sends the new weights
(``weights`` trait, at most once per animation frame and once more on pointer-up), Python
checks them (inside the complex, else projected with a warning) and makes them the family's
current point, which every other widget follows. The echo (``current`` trait) carries the
sequence number of the update it answers, so tests and the JS know when Python has caught up.
"""

from __future__ import annotations

import anywidget
import numpy as np
import traitlets

from . import _assets
from ._base import FamilyLink, as_weights, check_family, check_kwargs, log, topology
from .serialize import array_from_json, array_to_json

#: how far (in weight space) browser weights may leave the complex before Python projects them
INSIDE_TOL = 1e-7


class TugCanvas(anywidget.AnyWidget):
    """The family's current drawing; press near a point of any curve and drag it.

    Buttons: Sample (a random legal drawing), Morph (to a sampled drawing or an example, with a
    scrubber and play/pause), Reset (to an example). The stage shows when a tug is held back by
    the family's boundary.
    """

    _esm = _assets.esm("tug_canvas.js")
    _css = _assets.css()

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

    def __init__(self, family, ghosts: bool = True, size: int = 480, morph_steps: int = 60, **kwargs):
        check_kwargs("TugCanvas", kwargs, ("family", "ghosts", "size", "morph_steps"))
        check_family("TugCanvas", family)
        if not isinstance(size, (int, np.integer)) or size < 100:
            raise ValueError(f"size must be an integer number of pixels >= 100, got {size!r}")
        if not isinstance(morph_steps, (int, np.integer)) or morph_steps < 2:
            raise ValueError(f"morph_steps must be an integer >= 2, got {morph_steps!r}")
        super().__init__(**kwargs)
        self._family = family
        self._echo_seq = 0
        self._in_seq: int | None = None
        self._sample_seed = 0
        self.morph_steps = int(morph_steps)
        self.ghosts = bool(ghosts)
        self.size = int(size)
        self.topology = topology(family.drawings[0])
        self.examples = [array_to_json(d.points) for d in family.drawings]
        self.names = [str(n) for n in getattr(family, "names", [f"drawing {i + 1}" for i in range(family.n_d)])]
        self._link = FamilyLink(family, self._on_family, ("complex_version", "current"))
        self.on_msg(self._on_msg)
        self._send_geometry()
        self._send_current()

    @property
    def family(self):
        return self._family

    # ------------------------------------------------------------------ kernel -> browser
    def _send_geometry(self) -> None:
        fam = self._family
        space = getattr(fam, "space", None)
        if fam.complex is None or space is None or len(fam.complex) == 0:
            self.geometry = None
            self.status = "Build the family (Build in the carousel) to tug, sample and morph."
            return
        arr = space.tug_arrays()
        m, S = len(space.mesh.points), len(space.mesh.simplex_array)
        self.geometry = {
            "version": int(fam.complex_version),
            "nD": int(arr["nD"]), "nMax": int(arr["nMax"]), "nPoints": int(arr["nPoints"]),
            "nVertices": m, "nSimplices": S, "linear": bool(space.linear),
            "points": array_to_json(np.asarray(arr["points"], dtype=np.float64)),
            "simplices": array_to_json(np.asarray(arr["simplices"], dtype=np.int32)),
            "basis": array_to_json(np.asarray(arr["basis"], dtype=np.float64)),
            "coords": None if arr["coords"] is None else array_to_json(np.asarray(arr["coords"], dtype=np.float64)),
        }
        self.status = ""

    def _send_current(self, blocked: bool = False) -> None:
        fam = self._family
        w = np.asarray(fam.current, dtype=np.float64)
        self.current = {"weights": array_to_json(w), "points": array_to_json(fam.render(w).points),
                        "seq": int(self._echo_seq), "blocked": bool(blocked)}

    def _on_family(self, change) -> None:
        try:
            if change["name"] == "complex_version":
                self.morph_path = None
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
            w = as_weights(array_from_json(value.get("weights")), self._family.n_d, "weights from the browser")
            self.apply_weights(w, seq, blocked=bool(value.get("blocked", False)))
        except Exception as e:  # noqa: BLE001 - a bad update is dropped, never a crash
            log.warning("TugCanvas: ignoring a weights update: %s", e)
            if isinstance(seq, int) and not isinstance(seq, bool):
                self._echo_seq = max(self._echo_seq, seq)
                self._send_current()

    def apply_weights(self, w, seq: int, blocked: bool = False) -> np.ndarray:
        """Check browser weights and make them current; always echoes ``seq`` back."""
        fam = self._family
        w = as_weights(w, fam.n_d)
        if np.any(w < -1e-9) or abs(w.sum() - 1.0) > 1e-6:
            raise ValueError(f"weights are not convex (>= 0, sum 1): {w.tolist()}")
        w = np.clip(w, 0.0, None)
        w = w / w.sum()
        cx = fam.complex
        if cx is not None and len(cx) and not bool(cx.contains(w[None], tol=INSIDE_TOL)[0]):
            log.warning("TugCanvas: browser weights %s are outside the complex; projecting them",
                        np.round(w, 6).tolist())
            w = np.asarray(fam.project(fam.render(w)).weights, dtype=np.float64)
        self._in_seq = int(seq)
        try:
            fam.current = w
        finally:
            self._in_seq = None
        if self.current.get("seq") != seq or self.current.get("blocked") != blocked:
            self._echo_seq = int(seq)
            self._send_current(blocked=blocked)
        return w

    def _on_msg(self, _widget, content, buffers) -> None:
        try:
            self._dispatch(content)
        except Exception as e:  # noqa: BLE001
            log.warning("TugCanvas: message %r failed: %s", content, e)
            self.status = f"Error: {e}"

    def _dispatch(self, content) -> None:
        if not isinstance(content, dict) or not isinstance(content.get("type"), str):
            log.warning("TugCanvas: ignoring a message of unexpected shape: %r", content)
            return
        kind = content["type"]
        fam = self._family
        if kind == "sample":
            self.sample()
        elif kind == "reset":
            i = content.get("index")
            if isinstance(i, bool) or not isinstance(i, int) or not 0 <= i < fam.n_d:
                log.warning("TugCanvas: ignoring reset to example %r (the family has %d)", i, fam.n_d)
                return
            self.reset(i)
        elif kind == "morph":
            to = content.get("to", "sample")
            if to != "sample" and (isinstance(to, bool) or not isinstance(to, int) or not 0 <= to < fam.n_d):
                log.warning("TugCanvas: ignoring morph to %r", to)
                return
            self.morph(to)
        else:
            log.warning("TugCanvas: ignoring a message of unknown type %r", kind)

    # ------------------------------------------------------------------ the buttons
    def _need_complex(self) -> bool:
        if self._family.complex is None or len(self._family.complex) == 0:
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
        fam = self._family
        w = np.eye(fam.n_d)[i]
        if fam.complex is not None and len(fam.complex) and not bool(fam.complex.contains(w[None])[0]):
            w = np.asarray(fam.project(fam.drawings[i]).weights, dtype=np.float64)
        return w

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
        if to == "sample":
            # A random legal drawing that a legal morph reaches (the complex may have several parts).
            self._sample_seed += 1
            W, error = None, None
            for target in fam.sample(8, seed=self._sample_seed):
                try:
                    W = np.asarray(fam.morph(fam.current, target, steps=self.morph_steps), dtype=np.float64)
                    break
                except ValueError as e:
                    error = e
            if W is None:
                raise ValueError(f"no sampled drawing is reachable by a legal morph: {error}")
        else:
            W = np.asarray(fam.morph(fam.current, self._example_weights(int(to)), steps=self.morph_steps),
                           dtype=np.float64)
        pts = fam.render_batch(W).astype(np.float32)
        self.morph_path = {"weights": array_to_json(W), "points": array_to_json(pts),
                           "steps": int(len(W)), "version": int(fam.complex_version)}
        self.status = ""
        return W

    def close(self) -> None:
        if getattr(self, "_link", None) is not None:
            self._link.unlink()
        super().close()
