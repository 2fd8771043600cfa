"""Reading problem files (``_files.read_toml``): path types, unreadable files, encodings, line ends;
through ``load_robot``, ``load_field`` and the CLI as well."""

import re
import tomllib

import pytest

from basebot_plan import ParameterError, ProblemFileError, RobotParams, load_robot
from basebot_plan._files import default_problem_file, read_toml
from basebot_plan.cli import main
from basebot_plan.field import DEFAULT_FIELD_PATH, load_field

NOT_PATHS = [5, 2.5, ["robot.toml"], b"robot.toml"]
# a robot file that loads to the defaults, with a byte that is not UTF-8 in the comment of line 3
ROBOT_TEXT = b"# robot\n[shooter]\n# tuned \xff by hand\n"
BAD_OFFSET = ROBOT_TEXT.index(b"\xff")


class _PathLike:
    def __init__(self, path):
        self.path = path

    def __fspath__(self):
        return self.path

    def __repr__(self):
        return f"_PathLike({self.path!r})"


@pytest.mark.parametrize("path", [*NOT_PATHS, None, _PathLike(b"robot.toml")], ids=repr)
@pytest.mark.parametrize(
    "reader", [lambda p: read_toml(p, "robot file"), load_robot], ids=["read_toml", "load_robot"]
)
def test_a_path_that_is_not_a_str_or_path_like_is_a_parameter_error(reader, path):
    with pytest.raises(
        ParameterError, match="path must be a str or an os.PathLike giving a str, got "
    ) as info:
        reader(path)
    assert f"({type(path).__name__})" in str(info.value)


@pytest.mark.parametrize("path", NOT_PATHS, ids=repr)
def test_load_field_with_a_path_that_is_not_a_path_is_a_parameter_error(path):
    with pytest.raises(ParameterError, match="path must be a str or an os.PathLike"):
        load_field(path)


def test_str_path_like_and_traversable_paths_are_read(tmp_path):
    robot = tmp_path / "robot.toml"
    robot.write_bytes(b"[shooter]\n")
    for path in (robot, str(robot), _PathLike(str(robot))):
        assert load_robot(path) == RobotParams()
    shipped = default_problem_file("fields/decode.toml")
    assert read_toml(shipped, "field file") == read_toml(str(DEFAULT_FIELD_PATH), "field file")


@pytest.mark.parametrize("loader", [load_robot, load_field], ids=["load_robot", "load_field"])
def test_missing_files_folders_and_impossible_paths_are_problem_file_errors(tmp_path, loader):
    kind = "robot file" if loader is load_robot else "field file"
    for path, reason in (
        (tmp_path / "missing.toml", "No such file"),
        (tmp_path, "directory"),
        (f"{tmp_path}/a\0b.toml", "null byte"),
    ):
        with pytest.raises(ProblemFileError, match=f"cannot read {kind}: .*{reason}") as info:
            loader(path)
        assert info.value.path == str(path)


@pytest.mark.parametrize("loader", [load_robot, load_field], ids=["load_robot", "load_field"])
def test_a_file_that_is_not_utf8_names_the_file_byte_offset_and_line(tmp_path, loader):
    kind = "robot file" if loader is load_robot else "field file"
    path = tmp_path / "latin.toml"
    text = (
        ROBOT_TEXT if loader is load_robot else DEFAULT_FIELD_PATH.read_bytes().replace(b"\n", b" \xff\n", 1)
    )
    offset = BAD_OFFSET if loader is load_robot else text.index(b"\xff")
    path.write_bytes(text)
    with pytest.raises(ProblemFileError) as info:
        loader(path)
    err = info.value
    assert err.path == str(path) and err.line == (3 if loader is load_robot else 1)
    assert f"{kind} is not UTF-8 text: byte 0xff at byte offset {offset}" in str(err)
    assert str(err).startswith(f"{path}, line {err.line}: ")


def test_a_cut_multibyte_character_names_its_bytes(tmp_path):
    path = tmp_path / "cut.toml"
    path.write_bytes(b'name = "\xe2\x82"\n')  # the first two of the three bytes of "€"
    with pytest.raises(ProblemFileError, match=re.escape("bytes 0xe2 0x82 at byte offset 8")):
        read_toml(path, "field file")


def test_line_ends_are_read_as_read_text_reads_them(tmp_path):
    # CR LF and a lone CR become LF, as Path.read_text gave before the file was read as bytes
    text = 'a = 1\r\nb = """x\r\ny"""\rc = "z"\n'
    path = tmp_path / "ends.toml"
    path.write_bytes(text.encode())
    data = read_toml(path, "robot file")
    assert data == tomllib.loads(path.read_text(encoding="utf-8")) == {"a": 1, "b": "x\ny", "c": "z"}


def test_the_cli_reports_a_file_that_is_not_utf8_in_one_line(tmp_path, capsys):
    path = tmp_path / "robot.toml"
    path.write_bytes(ROBOT_TEXT)
    assert main(["shot", "--distance-ft", "8", "--robot", str(path)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(f"basebot-plan: error: {path}, line 3: robot file is not UTF-8 text: byte 0xff")


def test_nesting_up_to_the_bound_is_read_and_brackets_in_strings_and_comments_do_not_count(tmp_path):
    from basebot_plan._files import MAX_TOML_NESTING

    deep = "[" * MAX_TOML_NESTING + "]" * MAX_TOML_NESTING
    text = (
        f"a = {deep}\n"
        f'b = "{"[" * 100}"  # {"{" * 100}\n'
        f"c = '{'[' * 100}'\n"
        f'd = """\n{"[" * 100}\n"""\n'
        f"e = '''\n{'{' * 100}'''\n"
        f'f = "\\"{"[" * 100}"\n'
    )
    path = tmp_path / "nested.toml"
    path.write_text(text)
    assert read_toml(path, "field file") == tomllib.loads(text)
    path.write_text(text + f"g = [{deep}]\n")
    with pytest.raises(
        ProblemFileError, match=f"nests arrays and inline tables more than {MAX_TOML_NESTING}"
    ) as info:
        read_toml(path, "field file")
    assert info.value.line == 10


def test_a_byte_order_mark_keeps_byte_offsets_and_lines_of_the_file(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + ROBOT_TEXT)
    with pytest.raises(ProblemFileError, match=f"byte 0xff at byte offset {BAD_OFFSET + 3} ") as info:
        read_toml(path, "robot file")
    assert info.value.line == 3
    path.write_bytes(b"\xef\xbb\xbfa = 1\nb = = 2\n")
    with pytest.raises(ProblemFileError, match="not valid TOML") as info:
        read_toml(path, "robot file")
    assert info.value.line == 2


def test_a_file_of_exactly_the_bound_is_read(tmp_path):
    from basebot_plan._files import MAX_PROBLEM_FILE_BYTES

    path = tmp_path / "full.toml"
    path.write_bytes(b"a = 1\n" + b"#" * (MAX_PROBLEM_FILE_BYTES - 7) + b"\n")
    assert path.stat().st_size == MAX_PROBLEM_FILE_BYTES
    assert read_toml(path, "robot file") == {"a": 1}


@pytest.mark.parametrize(
    ("key_path", "line"),
    [("a", 1), ("t", 2), ("t.b", 3), ("t.c.d", 4), ("u.v", 6), ("u.v.w", 7), ("t.x", None), ("nope", None)],
)
def test_toml_key_line_finds_keys_tables_and_dotted_keys(tmp_path, key_path, line):
    from basebot_plan._files import toml_key_line

    path = tmp_path / "keys.toml"
    path.write_text('a = 1\n[t]\nb = 2\nc.d = 3\n# x = 4\n[ "u" . v ]\n"w" = 5\n')
    assert toml_key_line(path, key_path) == line
    assert toml_key_line(tmp_path / "missing.toml", "a") is None


def test_unclosed_strings_keep_the_nesting_scan_linear(tmp_path):
    # a line of `"\` pairs: a string scan that gave up and started again at every later quote was
    # quadratic (30 s for 80 kB); in a child with a timeout, so a regression fails instead of hanging
    import subprocess
    import sys

    from basebot_plan._files import MAX_PROBLEM_FILE_BYTES

    path = tmp_path / "quotes.toml"
    path.write_text("a = " + '"\\' * ((MAX_PROBLEM_FILE_BYTES - 4) // 2))
    script = "\n".join(
        [
            "import sys",
            "from basebot_plan import ProblemFileError",
            "from basebot_plan._files import read_toml",
            "try:",
            "    read_toml(sys.argv[1], 'robot file')",
            "except ProblemFileError as exc:",
            "    print('not valid TOML' in str(exc))",
        ]
    )
    done = subprocess.run(
        [sys.executable, "-c", script, str(path)], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0 and done.stdout.strip() == "True", done.stderr[-2000:]


def _deep_line_by_hand(text: str, max_depth: int) -> int | None:
    """The oracle: walk the characters, strings skipped, counting the nesting."""
    depth, line, in_string, escaped = 0, 1, False, False
    for ch in text:
        if in_string:
            in_string = escaped or ch != '"'
            escaped = not escaped and ch == "\\"
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            if depth > max_depth:
                return line
        elif ch in "]}":
            depth -= 1
        if ch == "\n":
            line += 1
    return None


def test_json_too_deep_finds_the_line_a_hand_walk_finds_across_chunks_and_strings(monkeypatch):
    import random

    from basebot_plan import _files

    monkeypatch.setattr(_files, "_JSON_DEPTH_CHUNK", 16)  # many chunks, brackets across their edges
    rng = random.Random(4)
    pieces = ["[", "]", "{", "}", '"a[b{"', '"x\\"]["', "1.5", ",", "\n", " "]
    for _ in range(300):
        text = "".join(rng.choice(pieces) for _ in range(rng.randint(0, 120)))
        for max_depth in (1, 3, 6):
            assert _files.json_too_deep(text, max_depth) == _deep_line_by_hand(text, max_depth), text
