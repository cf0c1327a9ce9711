"""Checks the sfwidgets site makes while Sphinx builds it; each failure is a Sphinx warning, so
``sphinx-build -W`` (scripts/docs.sh) stops on it.

- A public name of the API reference without a docstring of its own: a class, function or module,
  or a public method, property, class method or trait (its ``help``) of a documented class.
  Traits synced to the front end (``.tag(sync=True)``) without help are the widgets' drawing
  state, not API: they are left out of the reference.
- A notebook page with a widget output whose model is not in the page's saved widget state
  (the widget would show nothing).
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
import json
import re

from sphinx.errors import PycodeError
from sphinx.pycode import ModuleAnalyzer
from sphinx.util import inspect as sphinx_inspect
from sphinx.util import logging

logger = logging.getLogger(__name__)

# A docstring's "Parameters" section (numpydoc layout) lists "name : text", the text prose
# (continued on deeper-indented lines) or, in a few, a short type with the description below.
PARAM_ENTRY = re.compile(r"^(?P<names>[*\w][\w*, ]*?)\s*:(?:\s+(?P<text>.*))?$")

STATE_MIME = "application/vnd.jupyter.widget-state+json"
VIEW_RE = re.compile(r'<script type="application/vnd\.jupyter\.widget-view\+json">(.*?)</script>', re.S)


def _trait_type():
    try:
        from traitlets import TraitType
    except ImportError:  # pragma: no cover - traitlets is a dependency
        return ()
    return TraitType


def _trait_comment(trait) -> str:
    """The ``#:`` comment above a trait in its class's source, if any."""
    cls = getattr(trait, "this_class", None)
    if cls is None:
        return ""
    try:
        docs = ModuleAnalyzer.for_module(cls.__module__).find_attr_docs()
    except PycodeError:
        return ""
    return " ".join(docs.get((cls.__qualname__, trait.name), [])).strip()


def _own_doc(obj) -> str:
    """The docstring written for ``obj`` itself (not one inherited from a base class); a trait's
    is its ``help`` or its ``#:`` comment."""
    if isinstance(obj, _trait_type()):
        return obj.help or _trait_comment(obj)
    if isinstance(obj, property):
        obj = obj.fget
    elif isinstance(obj, functools.cached_property):
        obj = obj.func
    obj = getattr(obj, "__func__", obj)  # bound class methods
    doc = obj.__dict__.get("__doc__") if isinstance(obj, type) else getattr(obj, "__doc__", None)
    if isinstance(obj, type) and dataclasses.is_dataclass(obj) and (doc or "").startswith(obj.__name__ + "("):
        return ""  # the signature dataclass writes in when the class has no docstring
    return (doc or "").strip()


def _where(obj, name: str) -> str:
    """module.Class.member of a member, for the warning."""
    if isinstance(obj, _trait_type()):
        cls = getattr(obj, "this_class", None)
        return f"{cls.__module__}.{cls.__qualname__}.{name}" if cls else name
    target = getattr(obj, "fget", None) or getattr(obj, "func", None) or getattr(obj, "__func__", None) or obj
    return f"{getattr(target, '__module__', '?')}.{getattr(target, '__qualname__', name)}"


def _is_code_member(obj) -> bool:
    return (
        inspect.isfunction(obj)
        or inspect.ismethod(obj)
        or isinstance(obj, (property, functools.cached_property))
        or isinstance(obj, _trait_type())
    )


def skip_member(app, what, name, obj, skip, options):
    """Keep every public method/property/trait of our classes; warn when one has no docstring."""
    if what not in ("class", "exception") or name.startswith("_") or not _is_code_member(obj):
        return None
    if isinstance(obj, _trait_type()) and not _own_doc(obj) and obj.metadata.get("sync"):
        return True  # front-end drawing state
    module = getattr(getattr(obj, "fget", None) or getattr(obj, "func", None) or obj, "__module__", "") or ""
    if isinstance(obj, _trait_type()) or module.startswith("sfwidgets"):
        if not _own_doc(obj):
            logger.warning(
                f"public member {_where(obj, name)} has no docstring (add one in the source: what and why)",
                type="sfw",
                subtype="docstring",
            )
            return None
        return False
    return None


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip())


def _is_type(text: str) -> bool:
    """A short type ("int or None", "sequence of bool") rather than a sentence."""
    return len(text.split()) <= 6 and not text.rstrip().endswith((".", ",", ";"))


def parameter_fields(lines: list[str]) -> list[str]:
    """Turn each "Parameters" / "----------" section into Sphinx ``:param name: text`` fields."""
    out: list[str] = []
    i = 0
    while i < len(lines):
        line = lines[i]
        underline = lines[i + 1].strip() if i + 1 < len(lines) else ""
        if line.strip() != "Parameters" or not underline or set(underline) != {"-"}:
            out.append(line)
            i += 1
            continue
        base, i = _indent(line), i + 2
        entries: list[tuple[str, str, list[str]]] = []
        while i < len(lines):
            cur = lines[i]
            if not cur.strip():
                nxt = next((ln for ln in lines[i + 1 :] if ln.strip()), None)
                if nxt is None or _indent(nxt) < base or (_indent(nxt) == base and not PARAM_ENTRY.match(nxt.strip())):
                    break
                i += 1
                continue
            m = PARAM_ENTRY.match(cur.strip()) if _indent(cur) == base else None
            if m:
                entries.append((m["names"], m["text"] or "", []))
            elif _indent(cur) > base and entries:
                entries[-1][2].append(cur.strip())
            else:
                break
            i += 1
        for names, text, more in entries:
            if more and text and _is_type(text):
                text = f"({text})"
            for one in (n.strip().replace("*", "\\*") for n in names.split(",")):
                out.append(" " * base + f":param {one}: " + " ".join([text, *more]).strip())
        out.append("")
    return out


def class_signature(app, what, name, obj, options, signature, return_annotation):
    """traitlets classes: show the ``__init__`` signature, not HasTraits' ``(*args, **kwargs)``."""
    if what != "class" or not inspect.isclass(obj) or "__init__" not in vars(obj):
        return None
    try:
        from traitlets import HasTraits
    except ImportError:  # pragma: no cover - traitlets is a dependency
        return None
    if not issubclass(obj, HasTraits):
        return None
    sig = sphinx_inspect.signature(obj.__init__, bound_method=True)
    short = app.config.autodoc_typehints_format == "short"
    return (
        sphinx_inspect.stringify_signature(sig, show_return_annotation=False, unqualified_typehints=short),
        return_annotation,
    )


def process_docstring(app, what, name, obj, options, lines):
    """A trait's docstring is its help; a documented object without a docstring is an error;
    "Parameters" sections become Sphinx fields."""
    if isinstance(obj, _trait_type()):
        lines[:] = [_own_doc(obj)] if _own_doc(obj) else []
    if what in ("module", "class", "exception", "function") and not _own_doc(obj):
        logger.warning(
            f"{what} {name} has no docstring (add one in the source: what and why)", type="sfw", subtype="docstring"
        )
    if what in ("module", "class", "exception", "function", "method") and lines:
        lines[:] = parameter_fields(lines)


def check_widget_state(app, pagename, templatename, context, doctree):
    """Every widget view on a page must find its model in the page's saved widget state."""
    body = context.get("body") or ""
    views = [json.loads(v)["model_id"] for v in VIEW_RE.findall(body)]
    if not views:
        return
    state = None
    for js in context.get("script_files", []):
        attrs = getattr(js, "attributes", {}) or {}
        if attrs.get("type") == STATE_MIME:
            state = json.loads(attrs["body"])["state"]
    missing = [v for v in views if state is None or v not in state]
    if missing:
        logger.warning(
            f"{pagename}: {len(missing)} of {len(views)} widget outputs have no saved widget state "
            f"(model {missing[0]}); run the notebook with its widget state stored",
            type="sfw",
            subtype="widgets",
        )


def _canonical_target(target: str) -> str | None:
    """``sfwidgets.Family.sample`` (the public spelling) -> ``sfwidgets.family.Family.sample``."""
    import sfwidgets

    parts = target.split(".")
    if parts[0] != "sfwidgets":
        parts = ["sfwidgets", *parts]
    if len(parts) < 2 or parts[1] not in sfwidgets.__all__:
        return None
    obj, real, rest = sfwidgets, None, []
    for i, part in enumerate(parts[1:], start=1):
        obj = getattr(obj, part, None)
        if obj is None:
            return None
        if inspect.ismodule(obj):
            real, rest = obj.__name__, parts[i + 1 :]
        elif inspect.isclass(obj) or inspect.isfunction(obj):
            real, rest = f"{obj.__module__}.{obj.__qualname__}", parts[i + 1 :]
    if real is None:
        return None
    canonical = ".".join([real, *rest])
    return None if canonical == target else canonical


def resolve_public_name(app, env, node, contnode):
    """References may use the public names (``sfwidgets.register``, ``Drawing``): they resolve to
    where the object is documented, which is where it is defined."""
    if node.get("refdomain") != "py":
        return None
    real = _canonical_target(node.get("reftarget", ""))
    if real is None:
        return None
    return env.get_domain("py").resolve_xref(env, node["refdoc"], app.builder, node["reftype"], real, node, contnode)


def setup(app):
    app.connect("missing-reference", resolve_public_name)
    app.connect("autodoc-skip-member", skip_member)
    app.connect("autodoc-process-docstring", process_docstring)
    app.connect("autodoc-process-signature", class_signature)
    app.connect("html-page-context", check_widget_state)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
