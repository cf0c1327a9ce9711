"""Bounds on the work svgelements does for one SVG file, checked on the XML tree before it runs.

svgelements builds one object per element *instance*: every ``<use>`` copy of its target is
parsed again, every element copies the attribute dictionary it inherits from its ancestors
and re-parses the transforms they concatenate, and the CSS rules that match it are joined and
split again for it. A small file can therefore cost hours. This module

* makes ``<use>`` references what browsers see (:func:`resolve_use_references`): only a
  same-document ``#id`` refers to an element; svgelements looked up ``href[1:]`` of any
  value, so ``href="xid"`` or ``href=" #id"`` dodged every check;
* stops the XML parse at ``max_elements`` elements (:class:`CountingTreeBuilder`);
* counts the work of the expanded tree (:func:`check_work`): element instances, the points
  their path and points data hold, inherited attribute entries, inherited transform text,
  matched CSS text and embedded image data (decoded again for each copy), refusing a file
  over the budget with the element where it overflows;
* rewrites the CSS of ``<style>`` elements into one equivalent rule per selector at the
  start of the document (:func:`hoist_css`), so svgelements' CSS regexes (quadratic on
  malformed text) and its per-rule string appends (quadratic in repeated selectors) stay
  linear, and a ``<style>`` inside ``<use>``d content counts once;
* refuses transform and clip-path values whose parentheses do not pair up
  (:func:`check_parentheses`): svgelements' regexes rescan such a value from every
  ``name(`` to its end (a 200 kB transform took minutes).

Work is measured in *element equivalents*: one element instance is 1, and the other costs
are scaled by what they cost svgelements relative to one element, measured on the development
machine: an element ~50-130 us, an inherited attribute entry ~0.5 us and ~40 bytes kept, a
character of inherited transform ~0.8 us, a character of matched CSS ~0.08 us, a character of
an embedded ``data:`` image ~0.02 us and ~0.75 bytes kept per ``<use>`` copy. The weights below
round these so that a file at the bound costs about as much as ``max_elements`` plain elements.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

__all__ = [
    "ENTRIES_PER_ELEMENT",
    "FREE_ENTRIES",
    "TRANSFORM_CHARS_PER_ELEMENT",
    "CSS_CHARS_PER_ELEMENT",
    "IMAGE_CHARS_PER_ELEMENT",
    "MAX_CSS_CHARS",
    "BudgetError",
    "CountingTreeBuilder",
    "resolve_use_references",
    "parse_css",
    "hoist_css",
    "check_work",
    "check_parentheses",
    "style_entries",
    "svgelements_tag",
    "use_target",
]

ENTRIES_PER_ELEMENT = 50
FREE_ENTRIES = 10  # attribute entries per element included in its cost of 1 (defaults, root attributes, its own)
TRANSFORM_CHARS_PER_ELEMENT = 100
CSS_CHARS_PER_ELEMENT = 1000
IMAGE_CHARS_PER_ELEMENT = 1000  # data: URLs of <image>, decoded and kept once per instance
MAX_CSS_CHARS = 1_000_000  # all <style> rules once merged per selector

_SVG_NS = "{http://www.w3.org/2000/svg}"
_XLINK_HREF = "{http://www.w3.org/1999/xlink}href"
_BALANCED = re.compile(r"[^()]*+(?:\([^()]*+\)[^()]*+)*+")


class BudgetError(ValueError):
    """A bound is exceeded; ``element`` is the XML element it is charged to (or None)."""

    def __init__(self, message: str, element=None):
        super().__init__(message)
        self.element = element


def svgelements_tag(tag) -> str | None:
    """The tag name svgelements dispatches on: SVG-namespace or un-namespaced elements only."""
    if not isinstance(tag, str):
        return None
    if tag.startswith(_SVG_NS):
        return tag[len(_SVG_NS) :]
    return None if tag.startswith("{") else tag


def resolve_use_references(root: ET.Element) -> None:
    """Drop ``<use>`` references that are not ``#id`` (browsers draw nothing for them here).

    href wins over xlink:href (SVG 2, and svgelements); external files are never fetched.
    """
    for elem in root.iter():
        if svgelements_tag(elem.tag) != "use":
            continue
        url = elem.get("href") if "href" in elem.attrib else elem.get(_XLINK_HREF)
        if url is not None and not url.startswith("#"):
            elem.attrib.pop("href", None)
            elem.attrib.pop(_XLINK_HREF, None)


def use_target(elem: ET.Element, by_id: dict):
    """The element a ``<use>`` instantiates (after :func:`resolve_use_references`), or None."""
    if svgelements_tag(elem.tag) != "use":
        return None
    url = elem.get("href") if "href" in elem.attrib else elem.get(_XLINK_HREF)
    return by_id.get(url[1:]) if url else None


def check_parentheses(value: str, what: str) -> None:
    """Refuse a value whose parentheses do not pair up without nesting (svgelements rescans those)."""
    if not _BALANCED.fullmatch(value):
        raise BudgetError(f"malformed {what} value {value[:60]!r} (its parentheses do not pair up)")


def style_entries(style: str):
    """(key, value) of a style attribute or CSS body, split exactly as svgelements splits it."""
    for equate in style.split(";"):
        parts = equate.split(":")
        if len(parts) == 2:
            yield parts[0].strip(), parts[1].strip()


class CountingTreeBuilder(ET.TreeBuilder):
    """An ElementTree builder that stops at ``max_elements`` elements or 10 times as many attributes.

    The tree is bounded while it is built, not after: 12.5 million empty <g/> (50 MB) made a
    6 GB tree before any count was taken.
    """

    def __init__(self, max_elements: int):
        super().__init__()
        self.max_elements, self.elements, self.attributes = max_elements, 0, 0

    def start(self, tag, attrs):
        self.elements += 1
        self.attributes += len(attrs)
        if self.elements > self.max_elements or self.attributes > 10 * self.max_elements:
            raise BudgetError(
                f"the file has more than max_elements={self.max_elements} elements "
                f"(or more than {10 * self.max_elements} attributes); raise max_elements "
                "if the file is trusted"
            )
        return super().start(tag, attrs)


# ---------------------------------------------------------------------- CSS
def _strip_comments(text: str) -> str:
    """Remove /* */ comments (an unclosed one runs to the end, as in browsers) and svgelements' // comments."""
    out, i, n = [], 0, len(text)
    while i < n:
        j = text.find("/", i)
        if j < 0 or j + 1 >= n:
            out.append(text[i:])
            break
        nxt = text[j + 1]
        if nxt == "*":
            out.append(text[i:j])
            k = text.find("*/", j + 2)
            if k < 0:
                break
            i = k + 2
        elif nxt == "/":
            out.append(text[i:j])
            k = text.find("\n", j)
            if k < 0:
                break
            i = k
        else:
            out.append(text[i : j + 1])
            i = j + 1
    return "".join(out)


def _css_rules(text: str):
    """(selectors, body) as svgelements' findall of ``([^{]+)\\s*\\{\\s*([^}]+)\\s*\\}`` finds them, in linear time."""
    p, n = 0, len(text)
    while p < n:
        brace = text.find("{", p)
        if brace < 0:
            return
        close = text.find("}", brace + 1)
        if close < 0:
            return
        if brace == p or close == brace + 1:  # an empty selector or body: no match here, go on after the '{'
            p = brace + 1
            continue
        yield text[p:brace], text[brace + 1 : close]
        p = close + 1


def parse_css(texts) -> dict[str, str]:
    """The selector -> declarations map svgelements would build from these ``<style>`` texts."""
    merged: dict[str, list[str]] = {}
    total = 0
    for text in texts:
        text = _strip_comments(text)
        while "/*" in text or "//" in text:  # pieces joined by the removal can form new ones
            shorter = _strip_comments(text)
            if len(shorter) == len(text):
                break
            text = shorter
        for key, value in _css_rules(text.strip()):
            value = value.strip()
            for selector in key.strip().split(","):
                sel = selector.strip()
                if not sel:
                    continue  # never looked up
                parts = merged.setdefault(sel, [])
                if parts and not parts[-1].endswith(";"):
                    parts.append(";")
                parts.append(value)
                total += len(value) + 1
                if total > MAX_CSS_CHARS:
                    raise BudgetError(f"the <style> rules add up to more than {MAX_CSS_CHARS} characters")
    return {sel: "".join(parts) for sel, parts in merged.items()}


def hoist_css(root: ET.Element) -> dict[str, str]:
    """Replace every ``<style>`` by one rule per selector in a single ``<style>`` first in the root.

    CSS then applies to the whole document as in browsers (svgelements applied a <style> only
    to the elements after it). Returns the selector map, for :func:`check_work`.
    """
    parents = [(parent, child) for parent in root.iter() for child in parent if svgelements_tag(child.tag) == "style"]
    if not parents:
        return {}
    styles = parse_css(child.text or "" for _, child in parents)
    for parent, child in parents:
        parent.remove(child)
    for sel, value in styles.items():
        for key, entry in style_entries(value):
            if key in ("transform", "clip-path"):
                check_parentheses(entry, f"CSS {sel} {{{key}}}")
    hoisted = ET.Element(_SVG_NS + "style")
    hoisted.text = "\n".join(f"{sel}{{{value or ' '}}}" for sel, value in styles.items())
    root.insert(0, hoisted)
    return styles


# ---------------------------------------------------------------------- work
def _css_chars(elem: ET.Element, tag: str, styles: dict[str, str]) -> int:
    """Characters of CSS svgelements joins and splits for this element (as its parse does)."""
    if not styles:
        return 0
    size = len(styles.get("*", "")) + len(styles.get(tag, ""))
    elem_id = elem.get("id")
    if elem_id is not None:
        size += len(styles.get("#" + elem_id, ""))
    for cls in (elem.get("class") or "").split(" ") if elem.get("class") is not None else ():
        size += len(styles.get("." + cls, "")) + len(styles.get(f"{tag}.{cls}", ""))
    return size


def check_work(
    root: ET.Element,
    written_points,
    max_elements: int,
    max_points: int,
    styles: dict[str, str],
    describe=None,
    marker: str = "",
) -> int:
    """Refuse <use> cycles and files whose expanded tree needs more than the budget; returns the work.

    ``written_points(elem)`` is the number of points an element's own data holds; ``describe(elem)``
    names an element in messages; ``marker`` is an attribute the caller added (not counted). Each element
    instance costs 1, plus the attribute entries and transform text it inherits, plus the CSS
    it matches (scaled, see the module docstring; the first ``FREE_ENTRIES`` entries of each
    instance are part of its cost of 1); points are counted against ``max_points``,
    each <use> instance again.
    """
    describe = describe or _name
    by_id, keys = {}, {"color", "fill", "stroke"}  # svgelements starts every document with these three
    for elem in root.iter():
        if isinstance(elem.tag, str) and elem.get("id") is not None:
            by_id[elem.get("id")] = elem  # the last one wins, as in svgelements
        keys.update(elem.attrib)
        keys.update(k for k, _ in style_entries(elem.get("style", "")))
    for value in styles.values():
        keys.update(k for k, _ in style_entries(value))
    # An element's attribute dictionary holds each name once, so it has at most len(keys) entries.
    distinct = len(keys)
    # per element: (instances, points, inner entries, inner transform chars, css chars, image data chars)
    memo: dict[int, tuple[int, int, int, int, int, int]] = {}
    active: set[int] = set()
    stack = [(root, False)]
    while stack:
        elem, done = stack.pop()
        key = id(elem)
        if key in memo and not done:
            continue
        kids = [c for c in elem if isinstance(c.tag, str)]
        ref = use_target(elem, by_id)
        if ref is not None:
            kids.append(ref)
        if not done:
            active.add(key)
            stack.append((elem, True))
            for k in kids:
                if id(k) in active:
                    raise BudgetError(f"<use> reference cycle through {describe(k)}", elem)
                if id(k) not in memo:
                    stack.append((k, False))
            continue
        active.discard(key)
        tag = svgelements_tag(elem.tag) or ""
        own_entries = len(elem.attrib) - (marker in elem.attrib)
        own_transform = len(elem.get("transform", ""))
        for k_, v_ in style_entries(elem.get("style", "")):
            own_entries += 1
            if k_ == "transform":
                own_transform += len(v_)
        n = 1 + sum(memo[id(k)][0] for k in kids)
        points = written_points(elem) + sum(memo[id(k)][1] for k in kids)
        entries = own_entries * n + sum(memo[id(k)][2] for k in kids)
        transform = own_transform * n + sum(memo[id(k)][3] for k in kids)
        css = _css_chars(elem, tag, styles) + sum(memo[id(k)][4] for k in kids)
        url = (elem.get("href") if "href" in elem.attrib else elem.get(_XLINK_HREF)) if tag == "image" else None
        image = (len(url) if url and url.lstrip().startswith("data:") else 0) + sum(memo[id(k)][5] for k in kids)
        memo[key] = (n, points, entries, transform, css, image)
        if points > max_points:
            raise BudgetError(
                f"the file has more than max_points={max_points} points in total, counting each "
                "<use> instance; raise max_points or tolerance",
                elem,
            )
        work = _work(n, min(entries, n * distinct), transform, css, image)
        if work > max_elements:
            raise BudgetError(
                f"reading the file needs more than max_elements={max_elements} element-equivalents of work "
                f"({n} element instances counting each <use> copy, {min(entries, n * distinct)} inherited "
                f"attribute entries, "
                f"{transform} characters of inherited transforms, {css} characters of matched CSS, "
                f"{image} characters of embedded image data); "
                "raise max_elements if the file is trusted",
                elem,
            )
    n, _, entries, transform, css, image = memo[id(root)]
    return _work(n, min(entries, n * distinct), transform, css, image)


def _work(n: int, entries: int, transform: int, css: int, image: int) -> int:
    return (
        n
        + max(0, entries - FREE_ENTRIES * n) // ENTRIES_PER_ELEMENT
        + transform // TRANSFORM_CHARS_PER_ELEMENT
        + css // CSS_CHARS_PER_ELEMENT
        + image // IMAGE_CHARS_PER_ELEMENT
    )


def _name(elem: ET.Element) -> str:
    tag = elem.tag.rsplit("}", 1)[-1]
    return f'<{tag} id="{elem.get("id")}">' if elem.get("id") is not None else f"<{tag}>"
