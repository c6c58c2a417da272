"""``travnav parse``: text, --json, --jsonl (order kept), errors and exit codes."""

from __future__ import annotations

import json
from pathlib import Path

from typer.testing import CliRunner

from travnav.cli import app

runner = CliRunner()


def test_text_human_and_json() -> None:
    r = runner.invoke(app, ["parse", "Go through the curtain and watch out the chair."])
    assert r.exit_code == 0, r.output
    assert "curtain: traversable" in r.output and "chair: not traversable" in r.output
    r = runner.invoke(app, ["parse", "--json", "Head to the bed, avoid the cart."])
    assert r.exit_code == 0, r.output
    out = json.loads(r.output)
    assert out["goal"] == "bed"
    assert out["landmarks"] == [{"name": "cart", "traversable": False, "cue": "avoid",
                                 "span": [27, 31]}]


def test_jsonl_one_object_per_line_in_order(tmp_path: Path) -> None:
    texts = ["Thanks!", "pass thru the reeds", "Do not go through the curtain.", "Head to it"]
    f = tmp_path / "in.jsonl"
    f.write_text("\n".join(json.dumps({"text": t, "id": k}) for k, t in enumerate(texts)) + "\n")
    r = runner.invoke(app, ["parse", "--jsonl", str(f)])
    assert r.exit_code == 0, r.output
    rows = [json.loads(line) for line in r.output.splitlines()]
    assert [row["text"] for row in rows] == texts
    assert rows[0]["landmarks"] == [] and rows[0]["goal"] is None
    assert rows[1]["landmarks"][0]["name"] == "reeds" and rows[1]["landmarks"][0]["traversable"]
    assert rows[2]["landmarks"][0]["traversable"] is False


def test_errors(tmp_path: Path) -> None:
    r = runner.invoke(app, ["parse"])
    assert r.exit_code == 1 and "exactly one" in r.output
    r = runner.invoke(app, ["parse", "x", "--backend", "gpt9"])
    assert r.exit_code == 1 and "gpt9" in r.output
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"text": "ok"}\n{"txt": 3}\n')
    r = runner.invoke(app, ["parse", "--jsonl", str(bad)])
    assert r.exit_code == 1 and "line 2" in r.output and "bad.jsonl" in r.output
    bad.write_text("{not json\n")
    r = runner.invoke(app, ["parse", "--jsonl", str(bad)])
    assert r.exit_code == 1 and "line 1: not JSON" in r.output
    r = runner.invoke(app, ["parse", "--audio", str(tmp_path / "missing.wav")])
    assert r.exit_code == 1 and "missing.wav" in r.output


def test_openai_backend_unreachable_is_a_clean_error() -> None:
    r = runner.invoke(app, ["parse", "go thru it", "--backend", "openai", "--base-url",
                            "http://127.0.0.1:9/v1", "--timeout", "1"],
                      env={"OPENAI_API_KEY": "sk-SECRET-never-printed"})
    assert r.exit_code == 1 and "unreachable" in r.output
    assert "sk-SECRET" not in r.output
