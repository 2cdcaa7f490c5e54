"""scripts/validation_report.py re-makes sections 1-5 of docs/validation.md and keeps the rest."""
import importlib.util
import sys

import pytest

from support import ROOT

pytest.importorskip("matplotlib")


def _report(monkeypatch, docs):
    spec = importlib.util.spec_from_file_location("validation_report",
                                                  ROOT / "scripts" / "validation_report.py")
    mod = importlib.util.module_from_spec(spec)
    monkeypatch.setitem(sys.modules, "validation_report", mod)
    spec.loader.exec_module(mod)
    monkeypatch.setattr(mod, "DOCS", docs)
    return mod


def test_a_whole_run_keeps_the_sections_it_does_not_make(monkeypatch, tmp_path):
    vr = _report(monkeypatch, tmp_path)
    (tmp_path / "validation.md").write_text(
        "# Old\n\nold head\n\n## 1. Statics\n\nold 1\n\n## 1a. Hand-made\n\nkeep me\n\n"
        "## 5. Convergence\n\nold 5\n\n## 6. Rods\n\nkeep 6\n\n## 7. Bodies\n\nkeep 7\n")
    made = "# New\n\nnew head\n\n## 1. Statics\n\nnew 1\n\n## 5. Convergence\n\nnew 5\n"
    out = vr.keep_other_sections(made)
    assert out == ("# New\n\nnew head\n\n## 1. Statics\n\nnew 1\n\n## 1a. Hand-made\n\nkeep me\n\n"
                   "## 5. Convergence\n\nnew 5\n\n## 6. Rods\n\nkeep 6\n\n## 7. Bodies\n\n"
                   "keep 7\n")
    (tmp_path / "validation.md").unlink()
    assert vr.keep_other_sections(made) == made
