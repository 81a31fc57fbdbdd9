"""Reading JSON inputs: caps on size, nesting and number length checked before the work,
each one line naming the file and the field."""

from __future__ import annotations

import pytest

from rotclone_sim.errors import ConfigError
from rotclone_sim.jsonio import MAX_DEPTH, parse_json, read_json


def test_sound_json_reads_as_json_does():
    text = '{"a": [1, 2.5, {"b": "[{"}], "c": null, "d": -1e-3}'
    assert parse_json(text, "f.json", "fix") == {"a": [1, 2.5, {"b": "[{"}], "c": None, "d": -1e-3}


@pytest.mark.parametrize(
    "text, needle",
    [
        ("[" * 200_000 + "]" * 200_000, "f.json: nested 200000 levels deep, more than 64; fix"),
        ('{"x": {"rate_hz": ' + "9" * 5000 + "}}", "f.json: field x.rate_hz: a number of 5000"),
        ('{"l": [0, 1.' + "5" * 100 + "]}", "f.json: field l[1]: a number of 102 characters"),
        ('{"a": 1', "f.json: not JSON (line 1, column 8"),
    ],
)
def test_caps_and_syntax_are_one_line_naming_the_field(text, needle):
    with pytest.raises(ConfigError) as caught:
        parse_json(text, "f.json", "fix")
    assert needle in str(caught.value) and "\n" not in str(caught.value)


def test_nesting_to_the_cap_reads_and_strings_do_not_count():
    assert parse_json("[" * MAX_DEPTH + "]" * MAX_DEPTH, "f", "fix")
    assert parse_json('["' + "[" * 1000 + '"]', "f", "fix") == ["[" * 1000]


def test_a_file_over_the_size_cap_is_refused_unread(tmp_path):
    path = tmp_path / "big.json"
    path.write_text("[" + "0," * 100 + "0]")
    with pytest.raises(ConfigError, match=r"big.json: 203 bytes, more than the 100 read"):
        parse_json(path.read_text(), str(path), "fix", max_bytes=100)
    path.write_bytes(b'{"a": "\xff"}')
    with pytest.raises(ConfigError, match=r"big.json: not UTF-8 text \(byte 0xff at offset 7\)"):
        read_json(path, str(path), "fix")
