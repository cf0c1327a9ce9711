"""The 3-D scene of ComplexView as plain data: trace order, colours, corner positions, the
first camera, boundary faces and the empty figure. Pure functions (numpy and plotly objects, no
widget), so the shell in ``complex_view`` only fills traces in place.
"""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go

from ..complex import TET_FACES, boundary_face_mask
from ..figures.views import DEFAULT_VIEW, corner_positions, view_direction
from ..geometry.simplex import regular_simplex_embedding

# Trace order (indices into figure.data); names are the legend entries. The outline comes first:
# plotly's WebGL pick draws the traces in this order and a later one wins where two meet, so a
# point on the simplex's outer edge is picked (clicked) rather than the outline under it.
TRACES = (
    "outline",
    "tetrahedra",
    "triangles",
    "edges",
    "points",
    "vertices",
    "legal",
    "illegal",
    "unclassified",
    "current",
    "examples",
    "refined",
)
T = {name: i for i, name in enumerate(TRACES)}
COLORS = {
    "tetrahedra": "#1f5fd6",
    "triangles": "#2ca02c",
    "edges": "#d62728",
    "points": "#7b3fa0",
    "vertices": "#555555",
    "legal": "#2ca02c",
    "illegal": "#d62728",
    "unclassified": "#9a9a9a",
    "current": "#ff9f1a",
    "outline": "#9a9a9a",
    "refined": "#8c510a",
}
#: the legend's words for the traces (a trace is listed only while it has something to show)
LABELS = {
    "tetrahedra": "legal region (tetrahedra)",
    "triangles": "legal region (triangles)",
    "edges": "legal region (edges)",
    "points": "isolated legal points",
    "vertices": "complex vertices",
    "legal": "answered legal",
    "illegal": "answered illegal",
    "unclassified": "not asked",
    "current": "current drawing",
    "examples": "examples",
    "outline": "interpolation space",
    "refined": "refined mesh (darker: finer, darkest along the boundary)",
}
NAME_OF = {label: name for name, label in LABELS.items()}
#: traces hidden until their legend entry is clicked: thousands of markers would hide the fill
ON_DEMAND = ("vertices", "unclassified")
#: colours of the parts when "colour the parts" is on (part 1, part 2, ...; then repeating)
PART_COLORS = ("#2ca02c", "#1f77b4", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22")
#: nearly opaque (the legend's colour within 1 %), but drawn in plotly's translucent pass: an
#: opaque fill at the points' depth would take the clicks meant for the points on it
FILL_OPACITY = 0.99
#: flat colour, no shading: a flat region shows exactly its legend colour
FLAT_LIGHT = dict(ambient=1.0, diffuse=0.0, specular=0.0, roughness=1.0, fresnel=0.0)
#: refined meshes (4 to 6 drawings): at most this many of the simplices below the base level get a marker
MAX_REFINED_MARKERS = 3000
#: its markers' colours by refinement depth, pale (coarse) to dark (fine)
REFINED_SCALE = [[0.0, "#f6e8c3"], [0.5, "#d8b365"], [1.0, "#8c510a"]]


def embedding(n_d: int, corners=None) -> np.ndarray:
    """(n_d, 3) positions of the drawings' corners, edge length 1.

    3 and 4 drawings sit where the static figures put them (``figures.corner_positions``:
    drawing 1 on top), so the 3-D view and the stored figures share one orientation. For
    n_d > 4, the four ``corners`` span that tetrahedron and every other drawing sits at its
    centroid (the origin), so a weight vector maps to a point by its corner weights.
    """
    if n_d < 1:
        raise ValueError("a family needs at least one drawing")
    out = np.zeros((n_d, 3))
    if n_d in (3, 4):
        return corner_positions(n_d)
    if n_d < 3:
        e = regular_simplex_embedding(n_d)
        out[:, : e.shape[1]] = e
        return out
    corners = list(range(4)) if corners is None else [int(c) for c in corners]
    if len(corners) != 4 or len(set(corners)) != 4 or min(corners) < 0 or max(corners) >= n_d:
        raise ValueError(f"choose 4 different drawings out of 0..{n_d - 1} to span the view, got {corners}")
    out[corners] = corner_positions(4)
    return out


def first_camera(n_d: int) -> dict:
    """The camera the view opens with (and Reset returns to): a triangle seen from above, a
    tetrahedron from the static figures' default view, z up."""
    if n_d <= 3:
        return dict(eye=dict(x=0.0, y=0.0, z=2.0), up=dict(x=0.0, y=1.0, z=0.0), center=dict(x=0.0, y=0.0, z=0.0))
    d = 2.0 * view_direction(DEFAULT_VIEW)
    return dict(
        eye=dict(x=float(d[0]), y=float(d[1]), z=float(d[2])),
        up=dict(x=0.0, y=0.0, z=1.0),
        center=dict(x=0.0, y=0.0, z=0.0),
    )


def boundary_faces(tets: np.ndarray, owners: bool = False):
    """(F, 3) triangles on the boundary of a union of tetrahedra (faces of exactly one of them).

    Inner faces are hidden inside the translucent solid and would multiply the mesh size by up
    to four, so only the outer surface (including the walls of holes) is drawn. With
    ``owners``, also the (F,) row of ``tets`` each face belongs to (to colour it by its part).
    """
    tets = np.asarray(tets, dtype=np.int64).reshape(-1, 4)
    faces = np.sort(tets[:, TET_FACES].reshape(-1, 3), axis=1)
    keep = np.flatnonzero(boundary_face_mask(tets))
    keep = keep[np.lexsort(faces[keep].T[::-1])] if len(keep) else keep
    faces = faces[keep] if len(keep) else np.zeros((0, 3), dtype=np.int64)
    return (faces, keep // len(TET_FACES)) if owners else faces


def columns_with_gaps(P: np.ndarray) -> tuple[list, list, list]:
    """x, y, z lists of (k, 3) points with NaN as None (JSON has no NaN; plotly reads None as a gap)."""
    cols = []
    for c in range(3):
        col = P[:, c].tolist()
        if np.isnan(P[:, c]).any():
            col = [None if v != v else v for v in col]
        cols.append(col)
    return cols[0], cols[1], cols[2]


def scene_layout(height: int, n_d: int) -> go.Layout:
    """The scene's layout: no axes, a transparent background, and the first camera for n_d drawings."""
    axis = dict(visible=False, showbackground=False)
    return go.Layout(
        height=height,
        margin=dict(l=0, r=0, t=28, b=0),
        paper_bgcolor="rgba(0,0,0,0)",
        plot_bgcolor="rgba(0,0,0,0)",
        font=dict(color="#888"),
        uirevision="keep",
        title=dict(text="interpolation space", x=0.02, font=dict(size=13)),
        legend=dict(itemclick="toggle", bgcolor="rgba(0,0,0,0)"),
        # plotly's "reset camera to default" goes to its own default camera, not to ours;
        # "reset camera to last save" returns to the first view
        modebar=dict(remove=["resetCameraDefault3d"]),
        scene=dict(xaxis=axis, yaxis=axis, zaxis=axis, aspectmode="data", camera=first_camera(n_d)),
    )


def initial_traces() -> list:
    """One empty trace per name of ``TRACES``, in that order; the view fills them in place."""
    empty = dict(x=[], y=[], z=[])

    def mk(name, size, **kw):
        return go.Scatter3d(
            name=LABELS[name], mode="markers", **empty, **kw, marker=dict(size=size, color=COLORS[name])
        )

    return [
        go.Scatter3d(
            name=LABELS["outline"],
            mode="lines",
            **empty,
            line=dict(color=COLORS["outline"], width=2),
            hoverinfo="skip",
            showlegend=False,
        ),
        go.Mesh3d(
            name=LABELS["tetrahedra"],
            **empty,
            i=[],
            j=[],
            k=[],
            color=COLORS["tetrahedra"],
            opacity=0.22,
            flatshading=True,
            showlegend=False,
            hoverinfo="skip",
        ),
        go.Mesh3d(
            name=LABELS["triangles"],
            **empty,
            i=[],
            j=[],
            k=[],
            color=COLORS["triangles"],
            opacity=FILL_OPACITY,
            flatshading=True,
            lighting=FLAT_LIGHT,
            showlegend=False,
            hoverinfo="skip",
        ),
        go.Scatter3d(
            name=LABELS["edges"],
            mode="lines",
            **empty,
            line=dict(color=COLORS["edges"], width=5),
            hoverinfo="skip",
            showlegend=False,
        ),
        mk("points", 5, showlegend=False),
        mk(
            "vertices",
            2.5,
            hovertemplate="vertex %{customdata}<extra></extra>",
            customdata=[],
            visible="legendonly",
            showlegend=False,
        ),
        mk("legal", 3.5, customdata=[], hovertemplate="legal sample %{customdata}<extra></extra>", showlegend=False),
        mk(
            "illegal",
            3.5,
            customdata=[],
            hovertemplate="illegal sample %{customdata}<extra></extra>",
            showlegend=False,
        ),
        go.Scatter3d(
            name=LABELS["unclassified"],
            mode="markers",
            **empty,
            customdata=[],
            marker=dict(size=2, color=COLORS["unclassified"], opacity=0.35),
            visible="legendonly",
            hovertemplate="sample %{customdata}<extra></extra>",
            showlegend=False,
        ),
        go.Scatter3d(
            name=LABELS["current"],
            mode="markers",
            **empty,
            marker=dict(size=9, color=COLORS["current"], symbol="diamond", line=dict(color="#000", width=1)),
            hoverinfo="skip",
            showlegend=False,
        ),
        go.Scatter3d(
            name=LABELS["examples"],
            mode="markers+text",
            **empty,
            text=[],
            textposition="top center",
            marker=dict(size=3, color="#888"),
            hoverinfo="text",
            showlegend=False,
        ),
        go.Scatter3d(
            name=LABELS["refined"],
            mode="markers",
            **empty,
            marker=dict(size=2, color=COLORS["refined"], colorscale=REFINED_SCALE, opacity=0.6),
            hoverinfo="skip",
            showlegend=False,
        ),
    ]
