"""The test fixtures themselves: a missing tool is a skip locally and a failure in CI."""

from __future__ import annotations

import pytest

import conftest


def test_missing_poppler_skips_unless_required(monkeypatch):
    """Without poppler the picture tests skip (the README's test command passes on a machine
    with LibreOffice and no poppler); with ROCKETSHEET_REQUIRE_LIBREOFFICE=1 they fail."""
    monkeypatch.setattr(conftest.shutil, "which", lambda name: None)
    monkeypatch.delenv("ROCKETSHEET_REQUIRE_LIBREOFFICE", raising=False)
    with pytest.raises(pytest.skip.Exception, match="poppler-utils"):
        conftest.require_tools(("pdftoppm", "pdftotext"), "poppler-utils")
    monkeypatch.setenv("ROCKETSHEET_REQUIRE_LIBREOFFICE", "1")
    with pytest.raises(pytest.fail.Exception, match="required here"):
        conftest.require_tools(("pdftoppm", "pdftotext"), "poppler-utils")


def test_present_tools_pass(monkeypatch):
    monkeypatch.setattr(conftest.shutil, "which", lambda name: "/usr/bin/" + name)
    conftest.require_tools(("pdftoppm",), "poppler-utils")


def test_imported_after_sees_what_a_fresh_process_imported():
    """The layer tests' helper finds a module that was imported (so its ``== []`` can fail)."""
    from fresh_imports import imported_after
    assert imported_after(("json",), ("json", "openpyxl", "decimal")) == ["json"]
    assert imported_after(("decimal", "json"), ("openpyxl", "json", "decimal")) == \
        ["decimal", "json"]
