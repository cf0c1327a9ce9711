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

from sphinx.ext.napoleon import Config as NapoleonConfig
from sphinx.ext.napoleon.docstring import NumpyDocstring
from sphinx.pycode import ModuleAnalyzer
from sphinx.errors import PycodeError
from sphinx.util import logging

logger = logging.getLogger(__name__)

# The docstrings are numpydoc-style ("Parameters" / "----------" / "name : text"), where the text
# after the colon is prose, not a type to link. Napoleon reads them, used standalone (its
# documented Config use) rather than as an extension: as an extension it also reads a property's
# first line "Simplices as nodes: ..." as "type: description".
NAPOLEON = NapoleonConfig(napoleon_google_docstring=False, napoleon_numpy_docstring=True,
                          napoleon_use_param=False, napoleon_use_rtype=False)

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
    return (inspect.isfunction(obj) or inspect.ismethod(obj) or isinstance(obj, (property, functools.cached_property))
            or isinstance(obj, _trait_type()))


def skip_member(app, what, name, obj, skip, options):
    """Keep every public method/property/trait of our classes; warn when one has no docstring."""
    if what not in ("class", "exception") or name.startswith("_") or not _is_code_member(obj):
        return None
    if isinstance(obj, _trait_type()) and not _own_doc(obj) and obj.metadata.get("sync"):
        return True  # front-end drawing state
    module = getattr(getattr(obj, "fget", None) or getattr(obj, "func", None) or obj, "__module__", "") or ""
    if isinstance(obj, _trait_type()) or module.startswith("sfwidgets"):
        if not _own_doc(obj):
            logger.warning(f"public member {_where(obj, name)} has no docstring (add one in the source: what and why)",
                           type="sfw", subtype="docstring")
            return None
        return False
    return None


def process_docstring(app, what, name, obj, options, lines):
    """A trait's docstring is its help; a documented object without a docstring is an error;
    numpydoc sections of classes and functions become Sphinx fields."""
    if isinstance(obj, _trait_type()):
        lines[:] = [_own_doc(obj)] if _own_doc(obj) else []
    if what in ("module", "class", "exception", "function") and not _own_doc(obj):
        logger.warning(f"{what} {name} has no docstring (add one in the source: what and why)",
                       type="sfw", subtype="docstring")
    if what in ("module", "class", "exception", "function", "method") and lines:
        lines[:] = NumpyDocstring(lines, NAPOLEON, app, what, name, obj, options).lines()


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
        logger.warning(f"{pagename}: {len(missing)} of {len(views)} widget outputs have no saved widget state "
                       f"(model {missing[0]}); run the notebook with its widget state stored",
                       type="sfw", subtype="widgets")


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
            real, rest = obj.__name__, parts[i + 1:]
        elif inspect.isclass(obj) or inspect.isfunction(obj):
            real, rest = f"{obj.__module__}.{obj.__qualname__}", parts[i + 1:]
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
    app.connect("html-page-context", check_widget_state)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
