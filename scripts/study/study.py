"""A study file: read (PyYAML), checked, and expanded into design points.

A study names a platform, fixed run options, axes (lists or ranges over run options) and
optionally a search; or a list of `parts`, each such a study of its own.  Every point is the
fixed options plus one value of every axis.  Errors are `StudyError`s: one line saying what is
wrong, where, and what is allowed (the driver prints it and exits 2).
"""

import hashlib
import itertools
import json
import math
import os
import stat
import subprocess

import yaml

import holds as holds_mod
import plots as plots_mod


class StudyError(Exception):
    pass


# What a study may set comes from the boards themselves (`lensvp params --all --json`): every
# parameter by its path (`interp.variant`, `output_fifo.depth`, run as `--set PATH=VALUE`), or
# by the `lensvp run` option that is its alias, underscores for dashes (`interp`, `clock_mhz`).
# Besides the parameters, a few run options that are no parameter of the board:
# --out/--stats/--force/--quiet belong to the sweep; --trace-bus writes a file of its own.
RUN_OPTIONS = ["config", "board", "max_warnings", "quality", "firmware", "series"]
FLAGS = {"firmware", "quality", "series"}  # options without a value: true gives the flag, false leaves it out
# series: true records the point's line series (`--series` into the point's own series.csv), for
# the report's views inside a run (slack, FIFO occupancy, frame-store bandwidth over the frame).
SERIES_FILE = "series.csv"
# firmware also takes a value (--firmware host | FILE.elf): a string is passed as that value.
FLAG_VALUES = {"firmware"}
# At most this many points a study (each is a directory and a process); `lensvp sweep
# --max-points N` allows more.  Counted before anything is written.
MAX_POINTS = 10000
PART_KEYS = {"name", "platform", "options", "axes", "search", "description"}
REPORT_KEYS = ("plots", "pareto")  # the study's views (scripts/study/plots.py checks them)
SEARCHABLE = {"clock_mhz"}
# `platform: memory` studies the external DRAM alone: each point is one `lensvp memory` run
# (its figures as JSON), its names that command's options and the DRAM's parameters
# (`lensvp memory --list-params --json`: dram.tCK_ps, dram.policy, ... as --set PATH=VALUE).
MEMORY = "memory"
MEMORY_OPTIONS = ["preset", "pattern", "bytes", "burst", "stride", "tile", "pitch", "outstanding", "seed"]

_CATALOGS = {}


def default_lensvp():
    return os.environ.get("LENSVP") or os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))), "build", "lensvp")


def catalog(lensvp=None):
    """{platform: {name: {'path', 'option', 'kind', ...}}}: every name a study may use, per board."""
    lensvp = lensvp or default_lensvp()
    if lensvp in _CATALOGS:
        return _CATALOGS[lensvp]
    cat = {}
    for board in _ask(lensvp, ["params", "--all", "--json"], "the boards' parameters")["boards"]:
        names = {}
        for prm in board["params"]:
            if prm.get("option"):
                names[prm["option"][2:].replace("-", "_")] = prm
        for name in RUN_OPTIONS:
            names.setdefault(name, {"path": None, "option": "--" + name.replace("_", "-")})
        for prm in board["params"]:
            names.setdefault(prm["path"], prm)
        cat[board["platform"]] = names
    names = {name: {"path": None, "option": option_flag(name)} for name in MEMORY_OPTIONS}
    for prm in _ask(lensvp, ["memory", "--list-params", "--json"], "the DRAM's parameters"):
        names.setdefault(prm["path"], prm)
    cat[MEMORY] = names
    _CATALOGS[lensvp] = cat
    return cat


def _ask(lensvp, args, what):
    """The JSON `lensvp ARGS` prints (the catalog's sources)."""
    try:
        p = subprocess.run([lensvp] + args, capture_output=True, text=True, timeout=60)
    except OSError as e:
        raise StudyError(f"cannot ask {lensvp} for {what} ({e.strerror}); build it, or pass --lensvp")
    if p.returncode != 0:
        raise StudyError(f"{lensvp} {' '.join(args)} failed (exit {p.returncode}): {p.stderr.strip()}")
    return json.loads(p.stdout)


def option_flag(name):
    return "--" + name.replace("_", "-")


def run_args(platform, options):
    """The `lensvp run` arguments of one point's options: a parameter's path as --set
    PATH=VALUE, an option by its name."""
    args = ["memory"] if platform == MEMORY else ["run", "--platform", platform]
    for name in sorted(options):
        value = options[name]
        if name == "series":
            continue  # the point names its own file (point.run_lensvp)
        if name in FLAGS:
            if value is True:
                args.append(option_flag(name))
            elif isinstance(value, str):  # (check_flag let only a --firmware value through)
                args += [option_flag(name), value]
        elif "." in name:
            args += ["--set", f"{name}={format_value(value)}"]
        else:
            args += [option_flag(name), format_value(value)]
    return args


def format_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return ",".join(format_value(v) for v in value)
    return str(value)


def expand_range(spec, where):
    """{from, to, step} (both ends included) or {from, to, count}."""
    allowed = {"from", "to", "step", "count"}
    unknown = set(spec) - allowed
    if unknown:
        raise StudyError(f"{where}: unknown range key '{sorted(unknown)[0]}' (a range has from, to and step or count)")
    for key in ("from", "to"):
        if key not in spec or not isinstance(spec[key], (int, float)) or isinstance(spec[key], bool):
            raise StudyError(f"{where}: a range needs a number '{key}' (from, to and step or count)")
    lo, hi = spec["from"], spec["to"]
    if hi < lo:
        raise StudyError(f"{where}: range 'to' ({hi}) is below 'from' ({lo})")
    if ("step" in spec) == ("count" in spec):
        raise StudyError(f"{where}: a range needs exactly one of 'step' or 'count'")
    if "count" in spec:
        n = spec["count"]
        if not isinstance(n, int) or isinstance(n, bool) or n < 1 or (n == 1 and hi != lo):
            raise StudyError(f"{where}: range 'count' must be an integer >= 2 (1 when from == to), not {n!r}")
        if n > 100000:
            raise StudyError(f"{where}: range 'count' {n} gives more than 100000 values")
        values = [lo + (hi - lo) * i / (n - 1) for i in range(n)] if n > 1 else [lo]
    else:
        step = spec["step"]
        if not isinstance(step, (int, float)) or isinstance(step, bool) or step <= 0:
            raise StudyError(f"{where}: range 'step' must be a number > 0, not {step!r}")
        n = int(math.floor((hi - lo) / step + 1e-9)) + 1
        if n > 100000:
            raise StudyError(f"{where}: range gives {n} values (at most 100000)")
        values = [lo + i * step for i in range(n)]
    integral = all(isinstance(spec[k], int) for k in spec if k != "count")
    # Decimal steps (0.05) should give 0.15, not 0.15000000000000002.
    return [int(round(v)) if integral else round(v, 12) for v in values]


def check_option(platform, name, where, lensvp=None):
    names = catalog(lensvp)[platform]
    if not isinstance(name, str) or name not in names:
        raise StudyError(f"{where}: unknown run option '{name}' for platform {platform} "
                         f"(allowed: {', '.join(names)})")


def check_scalar(value, where):
    if isinstance(value, (dict, list)) or value is None:
        raise StudyError(f"{where}: a value must be a number, a string or true/false, not {value!r}")


def check_flag(name, value, where):
    """A flag takes true or false (YAML booleans); firmware also a string, its --firmware value."""
    if name not in FLAGS or isinstance(value, bool):
        return
    if name in FLAG_VALUES and isinstance(value, str) and value.strip() and value.lower() not in ("true", "false", "yes", "no", "on", "off"):
        return
    allowed = "true or false" + (", host or a FILE.elf" if name in FLAG_VALUES else "")
    raise StudyError(f"{where}: {name} is a flag: {value!r} is not one of {allowed} (YAML booleans unquoted)")


def check_name(name, where):
    """A study or part name names a directory and files: no path separators, no '..'."""
    if not name or "/" in name or "\\" in name or name in (".", "..") or "\0" in name:
        raise StudyError(f"{where}: name {name!r} must not be empty or hold '/', '\\' or be '.' or '..' "
                         "(it names the output directory)")


def parse_search(spec, platform, axes, options, where, lensvp=None):
    """`search: {clock_mhz: {low, high, tolerance|grid}}` (the minimum clock), or the general
    form `search: {param: P, goal: min|max, holds: EXPR, range: [LO, HI], tolerance|grid,
    format}` over any numeric parameter (README: "Searches")."""
    if isinstance(spec, dict) and "param" in spec:
        return parse_general_search(spec, platform, axes, options, where, lensvp)
    if not isinstance(spec, dict) or len(spec) != 1:
        raise StudyError(f"{where}: search names one option to search (allowed: {', '.join(sorted(SEARCHABLE))}), "
                         "or is {param: P, goal: min|max, holds: EXPR, range: [LO, HI]}")
    (name, body), = spec.items()
    if platform == MEMORY:
        raise StudyError(f"{where}: a memory study has no search (lensvp memory runs no clock to find)")
    if not isinstance(name, str) or name not in SEARCHABLE:
        raise StudyError(f"{where}: cannot search '{name}' (allowed: {', '.join(sorted(SEARCHABLE))}), "
                         "or any numeric parameter with search: {param: P, goal, holds, range}")
    if name in axes or name in options:
        raise StudyError(f"{where}: '{name}' is searched, so it cannot also be an axis or a fixed option")
    if body is not None and not isinstance(body, dict):
        raise StudyError(f"{where}.{name}: expected a mapping of low, high, tolerance, grid")
    body = dict(body or {})
    allowed = {"low", "high", "tolerance", "grid"}
    unknown = set(body) - allowed
    if unknown:
        raise StudyError(f"{where}.{name}: unknown key '{sorted(unknown)[0]}' (allowed: low, high, tolerance, grid)")
    s = {"option": name, "low": body.get("low", 1.0), "high": body.get("high", 400.0)}

    def positive(v):  # a finite number > 0 (not .nan, .inf or a boolean)
        return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0

    for key in ("low", "high"):
        if not positive(s[key]):
            raise StudyError(f"{where}.{name}: '{key}' must be a finite number > 0 (got {s[key]!r})")
    if s["high"] <= s["low"]:
        raise StudyError(f"{where}.{name}: 'high' ({s['high']}) must be above 'low' ({s['low']})")
    if "grid" in body:
        # Candidates are the integer multiples of the grid (e.g. the pixel clock: N core clocks a pixel).
        g = body["grid"]
        if not positive(g):
            raise StudyError(f"{where}.{name}: 'grid' must be a finite number > 0 (got {g!r})")
        if "tolerance" in body:
            raise StudyError(f"{where}.{name}: give 'grid' or 'tolerance', not both (a grid search is exact to one step)")
        s["grid"] = float(g)
        s["tolerance"] = float(g)
    else:
        t = body.get("tolerance", 0.1)
        if not positive(t):
            raise StudyError(f"{where}.{name}: 'tolerance' must be a finite number > 0 (got {t!r})")
        s["tolerance"] = float(t)
    return s



SEARCH_KEYS = ("param", "goal", "holds", "range", "tolerance", "grid", "format")
NUMERIC_KINDS = ("integer", "real")


def _finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def searchable(names):
    """The names of a board's numeric parameters that a search may take (no choice lists)."""
    return [n for n, prm in names.items() if prm.get("kind") in NUMERIC_KINDS and not prm.get("choices")]


def parse_general_search(spec, platform, axes, options, where, lensvp=None):
    """The general search, checked against the board's parameter (kind, min..max).  Returns what
    point.search() runs: {'param', 'path', 'kind', 'goal', 'holds', 'low', 'high', 'grid' or
    'tolerance', 'limits' [min, max] (how far a confirming run may step), 'format'}."""
    if platform == MEMORY:
        raise StudyError(f"{where}: a memory study has no search (lensvp memory runs no clock to find)")
    unknown = set(spec) - set(SEARCH_KEYS)
    if unknown:
        raise StudyError(f"{where}: unknown key '{sorted(unknown, key=str)[0]}' (allowed: {', '.join(SEARCH_KEYS)})")
    names = catalog(lensvp)[platform]
    name = spec["param"]
    numeric = searchable(names)
    if not isinstance(name, str) or name not in names:
        raise StudyError(f"{where}.param: unknown parameter {name!r} for platform {platform} "
                         f"(numeric ones: {', '.join(numeric)})")
    prm = names[name]
    kind = prm.get("kind")
    fmt = spec.get("format")
    if fmt is not None:
        if kind != "text":
            raise StudyError(f"{where}.format: only a text parameter takes a format ('{name}' is {kind or 'a run option'})")
        if not isinstance(fmt, str) or fmt.count("{}") != 1 or fmt.replace("{}", "").count("{") or \
                fmt.replace("{}", "").count("}"):
            raise StudyError(f"{where}.format: a text with one '{{}}' for the searched number (e.g. '{{}}' or "
                             f"'7,{{}}'), not {fmt!r}")
    elif kind not in NUMERIC_KINDS or prm.get("choices"):
        what = f"a choice of {prm.get('allowed')}" if prm.get("choices") else (f"{kind}" if kind else "a run option")
        hint = "; a number in a text parameter is searched with format: '{}' or e.g. '7,{}'" if kind == "text" else ""
        raise StudyError(f"{where}.param: cannot search '{name}' ({what}, not a number; numeric ones: "
                         f"{', '.join(numeric)}{hint})")
    path = prm.get("path") or name
    for other in list(axes) + list(options):
        if (names.get(other) or {}).get("path") == path or other in (name, path):
            raise StudyError(f"{where}: '{name}' is searched, so it cannot also be an axis or a fixed option ('{other}')")
    goal = spec.get("goal", "min")
    if goal not in ("min", "max"):
        raise StudyError(f"{where}.goal: min (the smallest value that holds) or max (the largest), not {goal!r}")
    holds = spec.get("holds", holds_mod.DEFAULT)
    try:
        holds_mod.parse(holds)
    except ValueError as e:
        raise StudyError(f"{where}.holds: {e}")
    rng = spec.get("range")
    if not isinstance(rng, list) or len(rng) != 2 or not all(_finite(v) for v in rng):
        raise StudyError(f"{where}.range: two finite numbers [LO, HI], not {rng!r}")
    lo, hi = rng
    if not lo < hi:
        raise StudyError(f"{where}.range: LO ({lo}) must be below HI ({hi})")
    # An integer parameter, and a text one (a count in its text: unit.multipliers), is searched on
    # whole numbers unless (text only) a tolerance is given.
    integer = kind == "integer" or (fmt is not None and "tolerance" not in spec)
    pmin, pmax = prm.get("min"), prm.get("max")
    if (pmin is not None and lo < pmin) or (pmax is not None and hi > pmax):
        raise StudyError(f"{where}.range: [{lo}, {hi}] is outside what '{name}' allows ({prm.get('allowed')})")
    if integer and not all(float(v).is_integer() for v in rng):
        raise StudyError(f"{where}.range: '{name}' is a whole number: the range's ends must be too, not {rng}")
    s = {"param": name, "path": path, "kind": kind, "goal": goal, "holds": " ".join(holds.split()),
         "low": int(lo) if integer else lo, "high": int(hi) if integer else hi,
         "limits": [pmin if pmin is not None else lo, pmax if pmax is not None else hi]}
    if fmt is not None:
        s["format"] = fmt
    if "grid" in spec and "tolerance" in spec:
        raise StudyError(f"{where}: give 'grid' or 'tolerance', not both (a grid search is exact to one step)")
    if "grid" in spec:
        g = spec["grid"]
        if not _finite(g) or g <= 0 or (integer and not float(g).is_integer()):
            raise StudyError(f"{where}.grid: a finite number > 0{' and whole' if integer else ''} (got {g!r})")
        s["grid"] = int(g) if integer else float(g)
    elif "tolerance" in spec:
        t = spec["tolerance"]
        if kind == "integer":
            raise StudyError(f"{where}.tolerance: '{name}' is a whole number: search it on a grid (default 1), not a tolerance")
        if not _finite(t) or t <= 0:
            raise StudyError(f"{where}.tolerance: a finite number > 0 (got {t!r})")
        s["tolerance"] = float(t)
    elif integer:
        s["grid"] = 1
    else:
        s["tolerance"] = (hi - lo) / 1000.0  # a thousandth of the range
    return s


def parse_part(raw, where, default_name, lensvp=None):
    if not isinstance(raw, dict):
        raise StudyError(f"{where}: expected a mapping with platform, options, axes, search")
    unknown = set(raw) - PART_KEYS
    if unknown:
        raise StudyError(f"{where}: unknown key '{sorted(unknown)[0]}' (allowed: {', '.join(sorted(PART_KEYS))})")
    platform = raw.get("platform")
    boards = catalog(lensvp)
    if not isinstance(platform, str) or platform not in boards:
        raise StudyError(f"{where}: platform must be one of {', '.join(boards)}, not {platform!r}")
    name = str(raw.get("name", default_name))
    check_name(name, f"{where}.name")
    options = raw.get("options") or {}
    if not isinstance(options, dict):
        raise StudyError(f"{where}.options: expected a mapping of run options")
    for key, value in options.items():
        check_option(platform, key, f"{where}.options", lensvp)
        check_scalar(value, f"{where}.options.{key}")
        check_flag(key, value, f"{where}.options.{key}")
    axes_raw = raw.get("axes") or {}
    if not isinstance(axes_raw, dict):
        raise StudyError(f"{where}.axes: expected a mapping of run option to a list or a range")
    axes = {}
    for key, spec in axes_raw.items():
        check_option(platform, key, f"{where}.axes", lensvp)
        if key in options:
            raise StudyError(f"{where}.axes.{key}: also a fixed option; give it in one place")
        if isinstance(spec, dict):
            values = expand_range(spec, f"{where}.axes.{key}")
        elif isinstance(spec, list):
            values = spec
        else:
            values = [spec]
        if not values:
            raise StudyError(f"{where}.axes.{key}: no values")
        for v in values:
            check_scalar(v, f"{where}.axes.{key}")
            check_flag(key, v, f"{where}.axes.{key}")
        axes[key] = values
    search = None
    if raw.get("search") is not None:
        search = parse_search(raw["search"], platform, axes, options, f"{where}.search", lensvp)
    return {"name": name, "platform": platform, "options": options, "axes": axes, "search": search,
            "description": str(raw.get("description", ""))}


def load(path, lensvp=None):
    """The study in PATH: {'name', 'path', 'parts': [...]}.  `lensvp` (default: $LENSVP, else
    build/lensvp) says which names the boards' parameters have."""
    try:
        return _load(path, lensvp)
    except (TypeError, ValueError, AttributeError, KeyError, OverflowError, RecursionError) as e:
        # (a value of a type no check above expected: still one line naming the file)
        raise StudyError(f"{path}: malformed study file ({type(e).__name__}: {' '.join(str(e).split())})")


MAX_STUDY_BYTES = 1 << 20  # a study file is a page of YAML


class _StrictLoader(yaml.SafeLoader):
    """YAML's safe loader that refuses a key given twice in one mapping (PyYAML keeps the last
    silently: `axes:` twice would sweep only the second)."""


def _mapping_without_duplicates(loader, node, deep=False):
    seen = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key '{key}' (first on line {seen[key] + 1})", key_node.start_mark)
        seen[key] = key_node.start_mark.line
    return loader.construct_mapping(node, deep)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping_without_duplicates)


def _read_study(path):
    """The study file's text: a regular file (a FIFO would block, /dev/zero never end) of at
    most MAX_STUDY_BYTES."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise StudyError(f"{path}: no such study file")
    except OSError as e:
        raise StudyError(f"{path}: cannot read the study file ({e.strerror})")
    if stat.S_ISDIR(st.st_mode):
        raise StudyError(f"{path}: is a directory, not a study file")
    if not stat.S_ISREG(st.st_mode):
        raise StudyError(f"{path}: not a regular file (a FIFO, socket or device; a study is a YAML file)")
    if st.st_size > MAX_STUDY_BYTES:
        raise StudyError(f"{path}: larger than {MAX_STUDY_BYTES} bytes (the limit for a study file)")
    try:
        with open(path, "rb") as f:
            data = f.read(MAX_STUDY_BYTES + 1)
    except OSError as e:
        raise StudyError(f"{path}: cannot read the study file ({e.strerror})")
    if len(data) > MAX_STUDY_BYTES:
        raise StudyError(f"{path}: larger than {MAX_STUDY_BYTES} bytes (the limit for a study file)")
    return data.decode("utf-8")


def _load(path, lensvp):
    try:
        raw = yaml.load(_read_study(path), Loader=_StrictLoader)
    except UnicodeDecodeError as e:
        raise StudyError(f"{path}: not UTF-8 text (byte {e.start})")
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        at = f" line {mark.line + 1}" if mark else ""
        what = " ".join(str(getattr(e, "problem", None) or e).split())  # one line
        raise StudyError(f"{path}{at}: not valid YAML ({what})")
    if not isinstance(raw, dict):
        raise StudyError(f"{path}: expected a mapping (platform, options, axes, search, or parts)")
    stem = os.path.splitext(os.path.basename(path))[0]
    name = str(raw.get("name", stem))
    check_name(name, f"{path}: name")
    # What the report draws (plots:, pareto:) belongs to the whole study, parts or not.
    views = {k: raw.pop(k) for k in REPORT_KEYS if k in raw}
    if "parts" in raw:
        extra = set(raw) - {"name", "description", "parts"}
        if extra:
            raise StudyError(f"{path}: '{sorted(extra)[0]}' belongs inside a part when the study has parts")
        if not isinstance(raw["parts"], list) or not raw["parts"]:
            raise StudyError(f"{path}: parts must be a non-empty list")
        parts = [parse_part(p, f"{path}: parts[{i}]", f"part{i}", lensvp) for i, p in enumerate(raw["parts"])]
        names = [p["name"] for p in parts]
        if len(set(names)) != len(names):
            raise StudyError(f"{path}: part names must differ ({names})")
    else:
        body = {k: v for k, v in raw.items() if k != "name"}
        parts = [parse_part(body, path, name, lensvp)]
    base = os.path.dirname(os.path.abspath(path))
    for part in parts:
        _resolve_files(part, base, lensvp)
    study = {"name": name, "path": os.path.abspath(path), "description": str(raw.get("description", "")),
             "parts": parts}
    study.update(plots_mod.parse_views(views, parts, path, lensvp))
    return study


def _resolve_files(part, base, lensvp):
    """A relative file name in a study (an input, a key script, a firmware image, a config) is
    the study file's neighbour, not the output directory's: made absolute against `base`."""
    names = catalog(lensvp).get(part["platform"], {})

    def is_file(key):
        prm = names.get(key) or {}
        return bool(prm.get("file")) or key in ("config", "firmware")

    def resolved(key, v):
        if not isinstance(v, str) or not v or v.startswith("@") or os.path.isabs(v) or not is_file(key):
            return v
        if key == "firmware" and v == "host":
            return v
        return os.path.normpath(os.path.join(base, v))

    part["options"] = {k: resolved(k, v) for k, v in part["options"].items()}
    part["axes"] = {k: [resolved(k, v) for v in vs] for k, vs in part["axes"].items()}


def point_id(platform, options, search):
    key = json.dumps({"platform": platform, "options": options, "search": search}, sort_keys=True)
    return hashlib.sha1(key.encode()).hexdigest()[:12]


def count_points(study):
    n = 0
    for part in study["parts"]:
        k = 1
        for values in part["axes"].values():
            k *= len(values)
        n += k
    return n


def points(study, max_points=MAX_POINTS):
    """Every design point: {'id', 'part', 'platform', 'axes' (this point's axis values), 'options'
    (fixed + axes), 'search'}.  More than max_points is refused before any is made."""
    n = count_points(study)
    if n > max_points:
        raise StudyError(f"{study['path']}: {n} points, more than the {max_points} allowed "
                         "(each is a directory and a run; lensvp sweep --max-points N allows more)")
    out = []
    for part in study["parts"]:
        names = list(part["axes"])
        for combo in itertools.product(*(part["axes"][n] for n in names)):
            axes = dict(zip(names, combo))
            options = dict(part["options"], **axes)
            out.append({"id": point_id(part["platform"], options, part["search"]), "part": part["name"],
                        "platform": part["platform"], "axes": axes, "options": options,
                        "search": part["search"]})
    seen = {}
    for p in out:
        if p["id"] in seen:
            raise StudyError(f"{study['path']}: parts '{seen[p['id']]}' and '{p['part']}' give the same point "
                             f"({p['platform']} {p['options']})")
        seen[p["id"]] = p["part"]
    return out


def axis_names(study):
    names = []
    for part in study["parts"]:
        for n in part["axes"]:
            if n not in names:
                names.append(n)
    return names
