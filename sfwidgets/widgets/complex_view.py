"""ComplexView: the interpolation simplex in 3-D with the complex, the sample points and the current point.

3 drawings give a regular triangle (drawn at z = 0), 4 a regular tetrahedron
(``regular_simplex_embedding``); with 5 or 6 drawings four chosen drawings span a
tetrahedron and the weight of the others goes to its centroid. Simplices are coloured by
dimension as in the paper's Fig. 4 (tetrahedra blue, drawn by their outer surface; triangles green; edges red). Every
trace has a fixed place, and updates change only the traces that changed, in place.

On a UnionFamily or ProductFamily the view shows one member (a subset or a part) at a time,
chosen with a dropdown (``member``): its complex, its sample points, and the composite's
current point as that member's weights (hidden when a union's current drawing is in another
subset). A click makes the clicked point the member's part of the composite's current point.
"""

from __future__ import annotations

import asyncio
import html
import itertools
import time

import ipywidgets as widgets
import numpy as np
import plotly.graph_objects as go
import traitlets

from ._base import (
    FamilyLink,
    ShowsMember,
    as_weights,
    check_family,
    check_kwargs,
    initial_member,
    is_composite,
    link_member,
    log,
    validated_member,
)
from .complex_scene import (  # noqa: F401 - the scene's names stay importable from here, as before
    COLORS,
    LABELS,
    MAX_REFINED_MARKERS,
    NAME_OF,
    PART_COLORS,
    TRACES,
    T,
    boundary_faces,
    columns_with_gaps,
    embedding,
    first_camera,
    initial_traces,
    scene_layout,
)
from .messages import problem_text
from .parts_words import Parts
from .snapshot import StaticSnapshot, complex_snapshot, family_summary

# What to redraw after a change of each Family trait.
_DIRTY = {"answers_version": {"samples"}, "complex_version": {"samples", "complex", "current"}, "current": {"current"}}


def _kernel_loop():
    """The running event loop when this runs inside an IPython kernel (which will run our callback
    right after the current message or cell), else None."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython comes with ipywidgets
        return None
    ip = get_ipython()
    if ip is None or getattr(ip, "kernel", None) is None:
        return None
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


class ComplexView(StaticSnapshot, ShowsMember, widgets.VBox):
    """The complex and the sample points of a Family in a plotly 3-D scene (``.figure``).

    Click a sample point or a complex vertex to make it the family's current point. On a
    composite, ``member`` (and the dropdown ``.member_select``) chooses the subset or part shown.
    """

    #: seconds between two figure updates while changes keep coming (in a kernel)
    min_interval = 0.1
    #: composites: the member (subset or part) shown
    member = traitlets.Int(0)

    def __init__(self, family, height: int = 520, member: int | None = None, **kwargs):
        check_kwargs("ComplexView", kwargs, ("family", "height", "member"))
        check_family("ComplexView", family)
        composite = is_composite(family)
        m = initial_member(family, member)
        self._family = family
        self._composite = composite
        self._ready = False
        self._target = family.families[m] if composite else family
        self._target_link = None
        self._dirty: set[str] = set()
        self._pending = None
        self._last_flush = 0.0
        # drawn whole as a plain Figure first; _set_target makes it a FigureWidget, which then
        # opens with the entire first figure (anywidget can lose updates sent while it loads)
        self.figure = go.Figure(data=initial_traces(), layout=scene_layout(height, self._target.n_d))
        self.status = widgets.HTML("")
        #: the parts of the legal region in words, and a switch to colour them apart
        self.parts_note = widgets.HTML("")
        self.color_parts = widgets.Checkbox(
            value=False,
            description="colour the parts",
            indent=False,
            layout=widgets.Layout(width="max-content", display="none"),
        )
        self.color_parts.observe(lambda _change: self._update_complex_now(), names="value")
        self.member_select = None
        self.corner_select = None
        self._corner_box = widgets.HBox([])
        super().__init__(**kwargs)
        self.member = m
        if composite:
            self.member_select = widgets.Dropdown(
                options=[(label, i) for i, label in enumerate(family.member_labels())],
                value=m,
                description=family.member_word.capitalize(),
                layout=widgets.Layout(width="max-content"),
                style={"description_width": "initial"},
            )
            traitlets.link((self.member_select, "value"), (self, "member"))
        self._link = FamilyLink(family, self._on_family, ("answers_version", "complex_version", "current"))
        self._set_target(m)
        self._ready = True

    def _summary(self) -> str:
        return family_summary(self._target)

    def _snapshot(self):
        return complex_snapshot(self._target)

    # ------------------------------------------------------------------ the member
    def _set_target(self, m: int) -> None:
        """Point the view at member m (or the family) and redraw everything for it."""
        self._target, self._target_link = link_member(
            self._family, m, self._target_link, self._on_family, ("answers_version", "complex_version")
        )
        n_d = self._target.n_d
        self._corners = list(range(min(4, n_d)))
        self._E = embedding(n_d, self._corners if n_d > 4 else None)
        self._vertex_w = np.zeros((0, n_d))
        self._sample_w = {s: np.zeros((0, n_d)) for s in ("legal", "illegal", "unclassified")}
        if self.corner_select is not None:
            self.corner_select.unobserve(self._on_corners, names="value")
            self.corner_select.close()
            self.corner_select = None
        self._corner_box.children = []
        if n_d > 4:
            labels = [(self._label(i), i) for i in range(n_d)]
            self.corner_select = widgets.SelectMultiple(
                options=labels,
                value=tuple(self._corners),
                rows=min(n_d, 6),
                description="Corners",
                layout=widgets.Layout(width="260px"),
            )
            self.corner_select.observe(self._on_corners, names="value")
            self._corner_box.children = [
                self.corner_select,
                widgets.HTML(
                    "<small>the 4 drawings that span the view; the others' weight goes to the centroid</small>"
                ),
            ]
        self.status.value = ""
        self._draw_target(m)
        if not isinstance(self.figure, go.FigureWidget):
            self.figure = go.FigureWidget(self.figure)
            for name in ("vertices", "legal", "illegal", "unclassified", "points"):
                self.figure.data[T[name]].on_click(self._on_click)
        children = [self.figure, self.status, widgets.HBox([self.color_parts, self.parts_note])]
        if n_d > 4:
            children.insert(0, self._corner_box)
        if self.member_select is not None:
            children.insert(0, self.member_select)
        self.children = children

    def _draw_target(self, m: int) -> None:
        n_d = self._target.n_d
        title = "interpolation space"
        if self._composite:
            title += f" \u00b7 {self._family.member_labels()[m]}"
        self._dirty = set()
        with self.figure.batch_update():
            self.figure.layout.title.text = title
            if self._ready:  # another member: its first view
                self.figure.layout.scene.camera = first_camera(n_d)
            self._update_outline()
            self._update_samples()
            self._update_complex()
            self._update_current()

    @traitlets.validate("member")
    def _validate_member(self, proposal):
        return validated_member(self._family, proposal["value"])

    @traitlets.observe("member")
    def _on_member(self, change) -> None:
        if getattr(self, "_ready", False):
            self._set_target(change["new"])

    def marker_link(self) -> dict | None:
        """How a page without Python moves the current marker: the figure's model id, the trace
        and the embedding (scene point = weights @ embedding); None on a composite."""
        if self._composite or not isinstance(self.figure, go.FigureWidget):
            return None
        return {"figure": self.figure.model_id, "trace": T["current"], "embedding": self._E.tolist()}

    def _current_weights(self):
        """The current point in the target's weights (None: not a drawing of this member)."""
        if self._composite:
            return self._family.member_weights(self.member)
        return self._family.current

    # ------------------------------------------------------------------ figure set-up
    def _label(self, i: int) -> str:
        names = getattr(self._target, "names", None)
        return str(names[i]) if names is not None and i < len(names) else f"drawing {i}"

    def _listed(self, name: str, present: bool) -> None:
        """List trace ``name`` in the legend only while it has something to show."""
        tr = self.figure.data[T[name]]
        if bool(tr.showlegend) != present:
            tr.showlegend = present

    def _xyz(self, W) -> tuple[list, list, list]:
        """Scene coordinates of weight rows; NaN rows become None (a gap in a line trace)."""
        return columns_with_gaps(np.asarray(W, dtype=np.float64).reshape(-1, self._target.n_d) @ self._E)

    # ------------------------------------------------------------------ updates (in place)
    def _update_outline(self) -> None:
        n_d = self._target.n_d
        shown = self._corners if n_d > 4 else list(range(n_d))
        eye = np.eye(n_d)
        segs = []
        for a, b in itertools.combinations(shown, 2):
            segs += [eye[a], eye[b], np.full(n_d, np.nan)]
        x, y, z = self._xyz(np.array(segs)) if segs else ([], [], [])
        tr = self.figure.data[T["outline"]]
        tr.x, tr.y, tr.z = x, y, z
        ex = self.figure.data[T["examples"]]
        ex.x, ex.y, ex.z = self._xyz(eye[shown])
        ex.text = [self._label(i) for i in shown]

    def _update_samples(self) -> None:
        fam = self._target
        ids, W, status = fam.sample_points()
        ids, W, status = np.asarray(ids), np.asarray(W, dtype=np.float64).reshape(-1, fam.n_d), np.asarray(status)
        for name, code in (("legal", 1), ("illegal", -1), ("unclassified", 0)):
            sel = status == code
            self._sample_w[name] = W[sel]
            tr = self.figure.data[T[name]]
            tr.x, tr.y, tr.z = self._xyz(W[sel])
            tr.customdata = ids[sel].tolist()
            self._listed(name, bool(sel.any()))

    def _update_complex(self) -> None:
        cx = self._target.complex
        data = self.figure.data
        by_part = self._update_parts(cx)
        if cx is None or len(cx) == 0:
            self._vertex_w = np.zeros((0, self._target.n_d))
            for name in ("tetrahedra", "triangles"):
                data[T[name]].update(x=[], y=[], z=[], i=[], j=[], k=[])
            for name in ("edges", "points", "vertices"):
                data[T[name]].update(x=[], y=[], z=[])
            for name in ("tetrahedra", "triangles", "edges", "points", "vertices"):
                self._listed(name, False)
            self._update_refined(None, None)
            return
        x, y, z = self._xyz(cx.points)
        sa, sizes = cx.simplex_array, cx.sizes
        tets = sa[sizes == 4, :4]
        faces, owner = boundary_faces(tets, owners=True)
        tris = sa[sizes == 3, :3] if sa.shape[1] >= 3 else np.zeros((0, 3), dtype=np.int64)
        # the simplex each drawn face comes from (its part colours the face)
        of_face = {"tetrahedra": np.flatnonzero(sizes == 4)[owner], "triangles": np.flatnonzero(sizes == 3)}
        for name, f in (("tetrahedra", faces), ("triangles", tris)):
            self._listed(name, bool(len(f)))
            if len(f):
                data[T[name]].update(x=x, y=y, z=z, i=f[:, 0].tolist(), j=f[:, 1].tolist(), k=f[:, 2].tolist())
            else:
                data[T[name]].update(x=[], y=[], z=[], i=[], j=[], k=[])
            self._colour_by_part(data[T[name]], cx, of_face[name] if by_part and len(f) else None)
        edges = sa[sizes == 2, :2] if sa.shape[1] >= 2 else np.zeros((0, 2), dtype=np.int64)
        P = cx.points @ self._E
        if len(edges):
            seg = np.concatenate([P[edges], np.full((len(edges), 1, 3), np.nan)], axis=1).reshape(-1, 3)
        else:
            seg = np.zeros((0, 3))
        ex, ey, ez = columns_with_gaps(seg)
        data[T["edges"]].update(x=ex, y=ey, z=ez)
        self._listed("edges", bool(len(edges)))
        pts = P[sa[sizes == 1, 0]]
        self._listed("points", bool(len(pts)))
        data[T["points"]].update(x=pts[:, 0].tolist(), y=pts[:, 1].tolist(), z=pts[:, 2].tolist())
        used = np.unique(sa[sa >= 0])
        self._vertex_w = cx.points[used]
        data[T["vertices"]].update(
            x=P[used, 0].tolist(), y=P[used, 1].tolist(), z=P[used, 2].tolist(), customdata=used.tolist()
        )
        self._listed("vertices", bool(len(used)))
        self._update_refined(cx, P)

    def _update_refined(self, cx, P) -> None:
        """A marker at the centre of each simplex whose leaf was bisected below the base level,
        coloured by that depth (at most MAX_REFINED_MARKERS, evenly spread)."""
        depth = getattr(cx.hierarchy, "refined_depth", None) if cx is not None else None
        rows = np.flatnonzero(depth > 0) if depth is not None else np.zeros(0, dtype=np.int64)
        rows = (
            rows[np.linspace(0, len(rows) - 1, MAX_REFINED_MARKERS).astype(np.int64)]
            if len(rows) > MAX_REFINED_MARKERS
            else rows
        )
        tr = self.figure.data[T["refined"]]
        if len(rows):
            sa, k = cx.simplex_array[rows], cx.sizes[rows]
            centre = np.where(sa >= 0, 1.0, 0.0)[:, :, None] * P[np.maximum(sa, 0)]
            c = centre.sum(axis=1) / k[:, None]
            tr.update(
                x=c[:, 0].tolist(),
                y=c[:, 1].tolist(),
                z=c[:, 2].tolist(),
                marker=dict(color=depth[rows].tolist(), cmin=1, cmax=max(2, int(depth.max()))),
            )
        else:
            tr.update(x=[], y=[], z=[])
        self._listed("refined", bool(len(rows)))

    def _update_complex_now(self) -> None:
        with self.figure.batch_update():
            self._update_complex()

    def _update_parts(self, cx) -> bool:
        """Name the parts under the plot; True when the fill is to be coloured by part."""
        n_d = self._target.n_d
        parts = Parts(cx, np.eye(n_d), [self._label(i) for i in range(n_d)]) if cx is not None and len(cx) else None
        text = parts.summary() if parts is not None else ""
        self.parts_note.value = f"<small>{text}</small>" if text else ""
        several = parts is not None and parts.n_regions > 1
        self.color_parts.layout.display = "" if several else "none"
        if not several or not self.color_parts.value:
            for name in ("tetrahedra", "triangles"):
                self._colour_by_part(self.figure.data[T[name]], cx, None)
        return several and bool(self.color_parts.value)

    @staticmethod
    def _colour_by_part(trace, cx, simplices) -> None:
        """Give each face of a mesh trace the colour of its simplex's part (None: one colour)."""
        if simplices is None:
            if trace.facecolor is not None:
                trace.facecolor = None
            return
        palette = np.array(PART_COLORS)
        trace.facecolor = palette[cx.component_of[simplices] % len(PART_COLORS)].tolist()

    def _update_current(self) -> None:
        cur = self._current_weights()
        tr = self.figure.data[T["current"]]
        self._listed("current", cur is not None)
        if cur is None:
            tr.x, tr.y, tr.z = [], [], []
            if self._composite and self._family.current is not None:
                self.status.value = (
                    f"<small>The current drawing is not in this {self._family.member_word}: "
                    "choose another one above, or click a point here.</small>"
                )
        else:
            tr.x, tr.y, tr.z = self._xyz(cur)
            if self.status.value.startswith("<small>The current drawing is not in"):
                self.status.value = ""

    def _on_family(self, change) -> None:
        self._dirty |= _DIRTY[change["name"]]
        self._schedule()

    def _schedule(self) -> None:
        """Redraw now outside an event loop; in a kernel, once after the current message or cell.

        A cell that answers 100 questions, or a drag that moves the current point 60 times a
        second, then sends one figure update per `min_interval` instead of one per change (the
        browser's WebGL redraw is the slow part).
        """
        loop = _kernel_loop()
        if loop is None:
            self.flush()
            return
        if self._pending is None:
            delay = max(0.0, self._last_flush + self.min_interval - time.monotonic())
            self._pending = loop.call_later(delay, self.flush)

    def flush(self) -> None:
        """Apply the pending updates to the figure (only the traces that changed)."""
        if self._pending is not None:
            self._pending.cancel()
            self._pending = None
        dirty, self._dirty = self._dirty, set()
        if not dirty:
            return
        try:
            with self.figure.batch_update():
                if "samples" in dirty:
                    self._update_samples()
                if "complex" in dirty:
                    self._update_complex()
                if "current" in dirty:
                    self._update_current()
        except Exception as e:  # noqa: BLE001 - a redraw error must not break the other widgets
            log.warning("ComplexView: update of %s failed: %s", sorted(dirty), e)
            self.status.value = f"<small>{html.escape(problem_text(e, 'update the 3-D view'))}</small>"
        self._last_flush = time.monotonic()

    def _on_corners(self, change) -> None:
        chosen = list(change["new"])
        if len(chosen) != 4:
            self.status.value = (
                f"<small>Choose exactly 4 drawings to span the view ({len(chosen)} chosen); "
                "the view keeps its corners until then.</small>"
            )
            return
        self.status.value = ""
        self._corners = chosen
        self._E = embedding(self._target.n_d, chosen)
        with self.figure.batch_update():
            self._update_outline()
            self._update_samples()
            self._update_complex()
            self._update_current()

    # ------------------------------------------------------------------ clicks
    def _on_click(self, trace, points, _selector) -> None:
        if not points.point_inds:
            return
        i = points.point_inds[0]
        name = NAME_OF.get(trace.name)
        if not isinstance(i, (int, np.integer)) or i < 0:
            return
        W = self._vertex_w if name in ("vertices", "points") else self._sample_w.get(name)
        if name == "points":  # isolated vertices: map back through their weights
            cx = self._target.complex
            W = cx.points[cx.simplex_array[cx.sizes == 1, 0]] if cx is not None else None
        if W is None or i >= len(W):
            return
        self.select(W[i])

    def select(self, weights) -> None:
        """Make ``weights`` the family's current point (what a click does). On a composite,
        ``weights`` are the shown member's: the composite's current point becomes that member
        drawing (a union) or gets that part (a product; the other parts keep theirs)."""
        w = as_weights(weights, self._target.n_d)
        cx = self._target.complex
        if cx is not None and len(cx) and not bool(cx.contains(w[None], tol=1e-7)[0]):
            log.warning("ComplexView: %s is outside the complex; not made current", np.round(w, 4).tolist())
            self.status.value = (
                "<small>That point is an illegal drawing, outside the legal region, so it was not "
                "selected: click a point inside the coloured region.</small>"
            )
            return
        try:
            self._family.current = self._family.with_member(self.member, w) if self._composite else w
            self.status.value = ""
        except Exception as e:  # noqa: BLE001 - e.g. an illegal sample point outside the complex
            log.warning("ComplexView: cannot make %s current: %s", np.round(w, 4).tolist(), e)
            self.status.value = f"<small>{html.escape(problem_text(e, 'select that point'))}</small>"

    def close(self) -> None:
        """Close the widget and its figure, and stop following the family."""
        if getattr(self, "_pending", None) is not None:
            self._pending.cancel()
        for name in ("_link", "_target_link"):
            if getattr(self, name, None) is not None:
                getattr(self, name).unlink()
        if getattr(self, "figure", None) is not None:
            self.figure.close()
        super().close()
