"""Tests that kill the surviving mutants of persistence.py (scripts/mutation.sh persistence):
each names the mutant it kills; each was seen to fail with that mutant planted by hand."""

from __future__ import annotations

import json

import pytest

from sfwidgets.persistence import FamilyFileError, events_digest, file_digest


def test_file_digest_of_a_file_it_has_not_seen(tmp_path):
    """A family file this process never read or wrote is parsed for its history hash: its
    events' digest, or a composite's stored `history_sha256` (kills file_digest__mutmut_10:
    `raw = None` gave "" for every such file, so a journal could not name its base)."""
    plain = tmp_path / "plain.json"
    plain.write_text(json.dumps({"format": "sfwidgets-family", "events": [[5, True], [9, False]]}))
    assert file_digest(plain) == events_digest([[5, True], [9, False]]) != ""
    composite = tmp_path / "composite.json"
    composite.write_text(json.dumps({"history_sha256": "ab" * 32, "members": []}))
    assert file_digest(composite) == "ab" * 32


def test_a_folder_in_place_of_a_family_file_is_a_family_file_error(tmp_path):
    """kills _load_json__mutmut_10 (read_regular_file without error=FamilyFileError: a plain
    ValueError, which callers that catch FamilyFileError let through)."""
    (tmp_path / "fam.json").mkdir()
    with pytest.raises(FamilyFileError, match="is a folder, not a regular file"):
        file_digest(tmp_path / "fam.json")


def test_file_digest_of_a_file_without_a_history_is_empty(tmp_path):
    """A JSON file with neither `events` nor `history_sha256` (another program's, a damaged
    one) has no history: "" (kills file_digest__mutmut_20: `or` for `and` raised a KeyError)."""
    other = tmp_path / "other.json"
    other.write_text(json.dumps({"format": "something else", "events": "not a list"}))
    assert file_digest(other) == ""
    bare = tmp_path / "bare.json"
    bare.write_text(json.dumps({"format": "sfwidgets-family"}))
    assert file_digest(bare) == ""
