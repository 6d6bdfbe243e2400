"""ebf's fast public functions against the published test vectors (tests/vectors/*.json).

The vectors are written by tools/make_vectors.py from ebf's *definitional* forms with exact
Fractions (the format is in tests/vectors/README.md). Here every case is re-computed twice with
the public functions that users call — the fast forms (dense transforms, commonality and
implicability products, the Kronecker GBT, ...):

* ``float``: the inputs converted to floats; every number must agree with the expected one within
  1e-12 (relative for magnitudes above 1, i.e. ``|got − expected| <= 1e-12 · max(1, |expected|)``);
* ``exact``: the inputs as Fractions; rational results must be Fractions *equal* to the expected
  ones, float quantities (entropies, the weight of conflict) agree within the same 1e-12.

A case whose expected value is ``{"error": Name}`` must raise ``ebf.Name`` on both paths.
Further checks: the files follow the format, are what the generator writes (``--check``), and the
aggregate-uncertainty maximizers are verified independently of ebf (compatibility with bel
exactly, maximality against a numerical optimizer).
"""

from __future__ import annotations

import importlib.util
import json
import math
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import ebf
from ebf import MassFunction
from ebf.recognition import learning

ROOT = Path(__file__).resolve().parent.parent
VECTORS = ROOT / "tests" / "vectors"
TOPICS = ("representations", "conversions", "rules", "conditioning", "conditional", "gbt", "decision", "uncertainty",
          "learning", "product")
TOL = 1e-12
#: looser tolerance where ebf's fast form is an LP or rounds: ebf.learning.mcd snaps its LP optimum to 12
#: decimals (so equal possibility levels stay equal), which moves a mass by up to ~1e-12
LOOSE = {"mcd": 1e-9, "mcd_approx": 1e-9, "belmax_ordered": 1e-9}


def is_error(expected) -> bool:
    return isinstance(expected, dict) and set(expected) == {"error"}


def load(topic: str) -> dict:
    with open(VECTORS / f"{topic}.json", encoding="utf-8") as fh:
        return json.load(fh)


DOCS = {topic: load(topic) for topic in TOPICS}
CASES = [case for topic in TOPICS for case in DOCS[topic]["cases"]]


# -- reading the JSON ------------------------------------------------------------------------------------------

def number(text: str, exact: bool):
    value = Fraction(text)
    return value if exact else float(value)


def mask(frame: str, subset: str) -> int:
    return sum(1 << frame.index(x) for x in subset)


def subset(frame: str, A: int) -> str:
    return "".join(x for i, x in enumerate(frame) if A >> i & 1)


def mass(frame: str, obj: dict, exact: bool) -> MassFunction:
    return MassFunction(frame, {s: number(v, exact) for s, v in obj.items()})


def labelled(obj: dict, exact: bool) -> dict:
    return {k: number(v, exact) for k, v in obj.items()}


def base_of(params: dict):
    return None if params["base"] == "e" else params["base"]


# -- results in the JSON's shape ----------------------------------------------------------------------------------

def mass_result(m: MassFunction) -> dict:
    frame = "".join(m.frame.labels)
    return {subset(frame, A): v for A, v in m.to_dict().items()}


def dense_result(frame: str, vector: np.ndarray, skip_full: bool = False) -> dict:
    full = (1 << len(frame)) - 1
    return {subset(frame, A): vector[A] for A in range(1 << len(frame)) if not (skip_full and A == full)}


def all_sets(frame: str) -> np.ndarray:
    """Boolean matrix of all 2^n subsets, row A = mask A (for vectorised GBT queries)."""
    return ebf.masks_to_bool(np.arange(1 << len(frame)), len(frame))


def _rule(name):
    return lambda c, x: mass_result(getattr(ebf, name)(*inputs_masses(c, x)))


def inputs_masses(case, exact):
    return [mass(case["frame"], case["inputs"][k], exact) for k in sorted(case["inputs"])]


def _representation(rep):
    def run(case, exact):
        m = mass(case["frame"], case["inputs"]["m"], exact)
        return dense_result(case["frame"], m.to_dense(rep), skip_full=rep == "w")
    return run


def _conversion(rep):
    def run(case, exact):
        frame = case["frame"]
        values = case["inputs"][rep]
        one = Fraction(1) if exact else 1.0
        vec = [number(values[subset(frame, A)], exact) if subset(frame, A) in values else one for A in range(1 << len(frame))]
        vec = np.array(vec, dtype=object if exact else float)
        return mass_result(MassFunction.from_dense(frame, vec, rep))
    return run


def _models(case, exact):
    return {w: mass(case["frame"], obj, exact) for w, obj in case["inputs"]["models"].items()}


def _likelihoods(case, exact):
    return [labelled(lik, exact) for lik in case["inputs"]["likelihoods"]]


def _tokens_to_set(text: str) -> list[tuple[str, str]]:
    """A joint subset of the product topic, "auav", as the list of pairs [("a", "u"), ("a", "v")]."""
    return [(text[i], text[i + 1]) for i in range(0, len(text), 2)]


def _joint(case, exact):
    P = ebf.product_frame(*case["params"]["factors"])
    return P, MassFunction(P, {frozenset(_tokens_to_set(k)): number(v, exact) for k, v in case["inputs"]["m"].items()})


def _joint_result(m: MassFunction) -> dict:
    return {"".join(x + y for (x, y) in m.frame.labels if m.frame.mask([(x, y)]) & A): v for A, v in m.to_dict().items()}


def _marginalize(case, exact):
    _, m = _joint(case, exact)
    return mass_result(ebf.marginalize(m, case["params"]["axis"]))


def _vacuous_extension(case, exact):
    factors, axis = case["params"]["factors"], case["params"]["axis"]
    P = ebf.product_frame(*factors)
    m = mass(factors[axis], case["inputs"]["m"], exact)
    return _joint_result(ebf.vacuous_extension(m, P, axis))


def _counts(case) -> list[int]:
    return [case["inputs"]["counts"][x] for x in case["frame"]]


def _gbt_form(form):
    def run(case, exact):
        frame, p = case["frame"], case["params"]
        liks = _likelihoods(case, exact)
        dense = dense_result(frame, ebf.gbt(frame, *liks, normalize=p["normalize"]).to_dense(form))
        if not exact:  # the log-space single-set formulas (2.71)-(2.73), vectorised over all sets
            g = ebf.GBT(frame, *liks, normalize=p["normalize"])
            direct = dense_result(frame, getattr(g, form)(all_sets(frame)))
            assert_matches(direct, case["expected"], exact=False, what=f"GBT.{form}")
        return dense
    return run


OPERATIONS = {
    **{rep: _representation(rep) for rep in ("m", "b", "bel", "pl", "q", "w")},
    **{f"from_{rep}": _conversion(rep) for rep in ("b", "bel", "pl", "q", "w")},
    **{rule: _rule(rule) for rule in ("conjunctive", "dempster", "disjunctive", "yager", "dubois_prade", "cautious")},
    "conflict_mass": lambda c, x: ebf.conflict_mass(*inputs_masses(c, x)),
    "weight_of_conflict": lambda c, x: ebf.conflict(*inputs_masses(c, x), base=base_of(c["params"])),
    "condition": lambda c, x: mass_result(ebf.condition(mass(c["frame"], c["inputs"]["m"], x), c["params"]["given"],
                                                        normalize=c["params"]["normalize"])),
    "set_conditional": lambda c, x: mass_result(ebf.set_conditional(_models(c, x), c["params"]["given"])),
    "set_conditional_bel": lambda c, x: ebf.set_conditional_bel(_models(c, x), c["params"]["given"], c["params"]["subset"]),
    "set_conditional_pl": lambda c, x: ebf.set_conditional_pl(_models(c, x), c["params"]["given"], c["params"]["subset"]),
    "gbt_m": lambda c, x: mass_result(ebf.gbt(c["frame"], *_likelihoods(c, x), normalize=c["params"]["normalize"])),
    **{f"gbt_{form}": _gbt_form(form) for form in ("bel", "pl", "q")},
    "gbt_posterior": lambda c, x: mass_result(ebf.gbt_posterior(mass(c["frame"], c["inputs"]["prior"], x), *_likelihoods(c, x),
                                                                normalize=c["params"]["normalize"])),
    "pignistic": lambda c, x: ebf.pignistic(mass(c["frame"], c["inputs"]["m"], x)),
    "expected_value": lambda c, x: ebf.expected_value(mass(c["frame"], c["inputs"]["m"], x), labelled(c["inputs"]["values"], x)),
    "shannon_entropy": lambda c, x: ebf.shannon_entropy(labelled(c["inputs"]["p"], x), base=base_of(c["params"])),
    "generalized_hartley": lambda c, x: ebf.generalized_hartley(mass(c["frame"], c["inputs"]["m"], x), base=base_of(c["params"])),
    "aggregate_uncertainty": lambda c, x: ebf.aggregate_uncertainty(mass(c["frame"], c["inputs"]["m"], x), base=base_of(c["params"])),
    "aggregate_uncertainty_distribution": lambda c, x: ebf.aggregate_uncertainty_distribution(mass(c["frame"], c["inputs"]["m"], x)),
    "pignistic_entropy": lambda c, x: ebf.pignistic_entropy(mass(c["frame"], c["inputs"]["m"], x), base=base_of(c["params"])),
    "predict": lambda c, x: mass_result(ebf.filtering.exact_predict(mass(c["frame"], c["inputs"]["m"], x),
                                                          {w: mass(c["frame"], o, x) for w, o in c["inputs"]["models"].items()})),
    "marginalize": _marginalize,
    "vacuous_extension": _vacuous_extension,
    "idm": lambda c, x: mass_result(learning.idm(c["frame"], _counts(c), s=c["params"]["s"])),
    "mcd": lambda c, x: mass_result(learning.mcd(c["frame"], _counts(c), alpha=c["params"]["alpha"])),
    "mcd_approx": lambda c, x: mass_result(learning.mcd_approx(c["frame"], _counts(c), alpha=c["params"]["alpha"])),
    "belmax_ordered": lambda c, x: mass_result(learning.belmax_ordered(c["frame"], _counts(c), alpha=c["params"]["alpha"])),
}


#: the product forms over dense vectors, which the public functions skip for these sparse inputs
PRODUCT_FORMS = {
    "conjunctive": _rule("conjunctive_by_commonalities"),     # Eq. (2.40)
    "dempster": _rule("dempster_by_commonalities"),           # Eq. (2.36)-(2.38)
    "disjunctive": _rule("disjunctive_by_implicabilities"),   # Eq. (2.42)
}


# -- comparison -----------------------------------------------------------------------------------------------------

def close(got, expected: float, tol: float = TOL) -> bool:
    return abs(float(got) - expected) <= tol * max(1.0, abs(expected))


def assert_value(got, expected, exact: bool, where: str, tol: float = TOL) -> None:
    if isinstance(expected, float):  # a float quantity: within 1e-12 on both paths
        assert isinstance(got, float), f"{where}: expected a float, got {got!r}"
        assert close(got, expected, tol), f"{where}: got {got!r}, expected {expected!r}"
    elif exact:
        assert isinstance(got, Fraction), f"{where}: the exact path returned {type(got).__name__} {got!r}, not a Fraction"
        assert got == Fraction(expected), f"{where}: got {got}, expected {expected}"
    else:
        assert close(got, float(Fraction(expected)), tol), f"{where}: got {float(got)!r}, expected {expected} = {float(Fraction(expected))!r}"


def assert_matches(got, expected, exact: bool, what: str = "result", tol: float = TOL) -> None:
    if isinstance(expected, dict):
        assert isinstance(got, dict), f"{what}: expected an object, got {got!r}"
        # listed keys must match; a key missing on one side means 0 (mass functions list focal sets only)
        for key in sorted(set(got) | set(expected)):
            want = expected.get(key, "0")
            have = got.get(key, Fraction(0) if exact else 0.0)
            assert_value(have, want, exact, f"{what}[{key!r}]", tol)
    else:
        assert_value(got, expected, exact, what, tol)


#: open defects of ebf that these vectors expose (strict: the test fails once the defect is fixed, so the
#: entry is removed then). The three issue-11 entries for ebf.conflict near total conflict (1 - K = 1e-12
#: and 2e-6) are fixed: conflict() sums the non-empty products instead of taking 1 - K.
KNOWN_EBF_DEFECTS: dict = {}


@pytest.mark.parametrize("arithmetic", ["float", "exact"])
@pytest.mark.parametrize("case", CASES, ids=[c["id"] for c in CASES])
def test_vector(case, arithmetic, request):
    exact = arithmetic == "exact"
    if (case["id"], arithmetic) in KNOWN_EBF_DEFECTS:
        request.applymarker(pytest.mark.xfail(reason=KNOWN_EBF_DEFECTS[case["id"], arithmetic], strict=True))
    runs = [("public", OPERATIONS[case["operation"]])]
    if case["operation"] in PRODUCT_FORMS:
        runs.append(("product form", PRODUCT_FORMS[case["operation"]]))
    expected = case["expected"]
    for name, run in runs:
        if is_error(expected):
            with pytest.raises(getattr(ebf, expected["error"])):
                run(case, exact)
        else:
            op = case["operation"]
            # the learned mass functions of MCD, MCD* and BelMax* are float results on both paths
            assert_matches(run(case, exact), expected, exact and op not in LOOSE, what=name, tol=LOOSE.get(op, TOL))


# -- the files themselves ---------------------------------------------------------------------------------------------

def test_every_operation_has_a_runner_and_cases():
    ops = {c["operation"] for c in CASES}
    assert ops == set(OPERATIONS), f"operations without a runner: {ops - set(OPERATIONS)}; without cases: {set(OPERATIONS) - ops}"


@pytest.mark.parametrize("topic", TOPICS)
def test_file_format(topic):
    doc = DOCS[topic]
    assert set(doc) == {"format", "topic", "description", "generator", "seed", "cases"}
    assert doc["format"] == "ebf-vectors/1" and doc["topic"] == topic and doc["generator"] == "tools/make_vectors.py"
    assert isinstance(doc["seed"], int) and doc["description"]
    ids = [c["id"] for c in doc["cases"]]
    assert ids == sorted(ids) and len(set(ids)) == len(ids)
    for case in doc["cases"]:
        assert set(case) == {"id", "operation", "frame", "inputs", "params", "expected"}, case["id"]
        frame = case["frame"]
        topic_, op, num = case["id"].split("/")
        assert topic_ == topic and op == case["operation"] and len(num) == 3 and num.isdigit()
        if topic == "product":  # a joint frame of two-character tokens "xy", row-major; see the README
            f1, f2 = case["params"]["factors"]
            tokens = [x + y for x in f1 for y in f2]
            assert f1 == "abcdef"[:len(f1)] and f2 == "uvwxyz"[:len(f2)] and frame == "".join(tokens), case["id"]
            joint = case["inputs"]["m"] if op == "marginalize" else case["expected"]
            for key in joint:
                pairs = [key[i:i + 2] for i in range(0, len(key), 2)]
                assert len(key) % 2 == 0 and pairs == [t for t in tokens if t in pairs], (case["id"], key)
            continue
        assert (1 <= len(frame) <= 6 or 10 <= len(frame) <= 12) and frame == "abcdefghijkl"[:len(frame)], case["id"]
        for name, value in case["inputs"].items():
            if name == "counts":
                assert list(value) == list(frame) and all(isinstance(k, int) and k >= 0 for k in value.values()), case["id"]
                continue
            objs = value if isinstance(value, list) else list(value.values()) if name == "models" else [value]
            for obj in objs:
                for key, text in obj.items():
                    labels = frame
                    assert all(x in labels for x in key) and key == "".join(x for x in labels if x in key), (case["id"], key)
                    Fraction(text)  # every value is a rational string


def test_mass_inputs_are_mass_functions():
    """Every mass-function input lists focal sets only (no zeros) and sums to exactly 1."""
    for case in CASES:
        for name, value in case["inputs"].items():
            objs = value.values() if name == "models" else [value] if name in ("m", "m1", "m2", "m3", "prior") else []
            for obj in objs:
                masses = [Fraction(v) for v in obj.values()]
                assert all(v > 0 for v in masses) and sum(masses) == 1, (case["id"], name)


def test_representation_objects_cover_every_subset():
    n_full = {"m", "b", "bel", "pl", "q", "gbt_bel", "gbt_pl", "gbt_q"}
    for case in CASES:
        n = len(case["frame"])
        if case["operation"] in n_full and not is_error(case["expected"]):
            assert len(case["expected"]) == 2 ** n, case["id"]
        if case["operation"] == "w" and not is_error(case["expected"]):
            assert len(case["expected"]) == 2 ** n - 1 and case["frame"] not in case["expected"], case["id"]
        if case["operation"].startswith("from_"):
            rep = case["operation"][5:]
            assert len(case["inputs"][rep]) == 2 ** n - (rep == "w"), case["id"]


def test_vectors_cover_the_required_ground():
    """Frames of 1-6 elements, the special classes of input, and error cases in the rules."""
    assert {len(c["frame"]) for c in CASES if not c["id"].startswith("product/")} == set(range(1, 7)) | {10, 11, 12}
    assert {tuple(map(len, c["params"]["factors"])) for c in DOCS["product"]["cases"]} >= {(1, 2), (2, 3), (3, 3)}
    ms = [MassFunction(c["frame"], {k: Fraction(v) for k, v in c["inputs"]["m"].items()})
          for c in DOCS["representations"]["cases"]]
    assert any(not m.is_normalized for m in ms) and any(m.is_dogmatic for m in ms)
    assert any(m.is_bayesian and len(m) > 1 for m in ms) and any(m.is_consonant and len(m) > 2 for m in ms)
    rule_errors = {c["expected"]["error"] for c in DOCS["rules"]["cases"] if is_error(c["expected"])}
    assert {"TotalConflictError", "DogmaticError"} <= rule_errors
    high = [c for c in DOCS["rules"]["cases"] if c["operation"] == "conflict_mass" and Fraction(c["expected"]) >= Fraction(9, 10)]
    assert len(high) >= 5
    assert {(c["params"]["normalize"]) for c in DOCS["conditioning"]["cases"]} == {True, False}
    assert max(len(c["inputs"]["likelihoods"]) for c in DOCS["gbt"]["cases"]) >= 3


def test_total_size_is_modest():
    total = sum(p.stat().st_size for p in VECTORS.glob("*.json"))
    assert total < 2 * 1024 * 1024, f"the vectors take {total} bytes"


def _load_generator():
    spec = importlib.util.spec_from_file_location("make_vectors", ROOT / "tools" / "make_vectors.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_generator_check_passes(capsys):
    """`python tools/make_vectors.py --check`: the committed files are exactly what the generator writes."""
    assert _load_generator().main(["--check"]) == 0, capsys.readouterr().err


def test_generator_check_detects_a_change(tmp_path, capsys):
    """--check fails on a changed value, a missing file and a stray file."""
    gen = _load_generator()
    for path in VECTORS.glob("*.json"):
        (tmp_path / path.name).write_bytes(path.read_bytes())
    rules = tmp_path / "rules.json"
    rules.write_text(rules.read_text(encoding="utf-8").replace('"1/100"', '"1/101"', 1), encoding="utf-8")
    (tmp_path / "gbt.json").unlink()
    (tmp_path / "extra.json").write_text("{}", encoding="utf-8")
    assert gen.main(["--check", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err
    assert "rules.json differs" in err and "gbt.json is missing" in err and "extra.json is not generated" in err


def test_floats_have_17_significant_digits():
    """Float quantities are written as the nearest double with 17 significant digits (or fewer for exact zeros)."""
    text = (VECTORS / "uncertainty.json").read_text(encoding="utf-8")
    doc = json.loads(text)
    floats = [c["expected"] for c in doc["cases"] if isinstance(c["expected"], float)]
    assert floats and all(f"{x:.17g}" in text or x == 0 or float(x).is_integer() for x in floats)


# -- the aggregate-uncertainty maximizers, checked without ebf ----------------------------------------------------------------

AU_CASES = [c for c in DOCS["uncertainty"]["cases"] if c["operation"] == "aggregate_uncertainty_distribution"]


@pytest.mark.parametrize("case", AU_CASES, ids=[c["id"] for c in AU_CASES])
def test_au_distribution_is_compatible_and_maximal(case):
    """P_AU is a probability with P(A) >= bel(A) for every A (exactly), and no compatible P has larger entropy."""
    from scipy.optimize import minimize

    frame = case["frame"]
    n = len(frame)
    m = {mask(frame, s): Fraction(v) for s, v in case["inputs"]["m"].items()}
    p = [Fraction(case["expected"][x]) for x in frame]
    assert sum(p) == 1 and all(x >= 0 for x in p)
    bel = [sum(v for B, v in m.items() if B and B & ~A == 0) for A in range(1 << n)]
    prob = [sum(p[i] for i in range(n) if A >> i & 1) for A in range(1 << n)]
    assert all(prob[A] >= bel[A] for A in range(1 << n))

    def entropy(x):
        x = np.asarray(x, dtype=float)
        return float(-sum(v * math.log2(v) for v in x if v > 0))

    rows = ebf.masks_to_bool(np.arange(1, 1 << n), n).astype(float)
    bel_f = np.array([float(b) for b in bel[1:]])
    constraints = [{"type": "ineq", "fun": lambda x: rows @ x - bel_f, "jac": lambda x: rows},
                   {"type": "eq", "fun": lambda x: x.sum() - 1, "jac": lambda x: np.ones(n)}]
    best = -np.inf
    for start in (np.full(n, 1 / n), np.array([float(v) for v in p])):
        res = minimize(lambda x: -entropy(np.clip(x, 0, 1)), start, method="SLSQP", bounds=[(0, 1)] * n,
                       constraints=constraints, options={"ftol": 1e-12, "maxiter": 500})
        x = np.clip(res.x, 0, 1)
        if np.all(rows @ x >= bel_f - 1e-9) and abs(x.sum() - 1) < 1e-9:
            best = max(best, entropy(x))
    assert best > -np.inf, "the optimizer found no feasible point"
    assert entropy([float(v) for v in p]) >= best - 1e-7


# -- the adapter example ---------------------------------------------------------------------------------------------------

def test_adapter_example_passes_everything_it_implements(capsys):
    """examples/check_against_vectors.py (pure Python, no ebf) reproduces every case it implements."""
    spec = importlib.util.spec_from_file_location("check_against_vectors", ROOT / "examples" / "check_against_vectors.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    assert example.main([]) == 0
    out = capsys.readouterr().out
    assert "total:" in out and " 0 failed" in out.splitlines()[-1]
    results = example.run_vectors(VECTORS)
    assert set(results) == set(TOPICS) and sum(c["failed"] for c in results.values()) == 0
    passed_ops = {k[len("passed:"):] for c in results.values() for k in c if k.startswith("passed:")}
    assert passed_ops == set(example.ADAPTERS), f"implemented but never exercised: {set(example.ADAPTERS) - passed_ops}"
    # every operation family of the vectors is covered: nothing is skipped
    assert passed_ops == {c["operation"] for c in CASES} and all(c["skipped"] == 0 for c in results.values())


def _example_module():
    spec = importlib.util.spec_from_file_location("check_against_vectors", ROOT / "examples" / "check_against_vectors.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)
    return example


@pytest.mark.parametrize("bad", ["1e-10000000", "0.5", "1/0", "+1/2", " 1/2", "nan", "1/-3", "9" * 401, 0.5, None])
def test_adapter_example_refuses_malformed_values_quickly(tmp_path, capsys, bad):
    """A downloaded vector file with a value that is not 'p/q' (e.g. "1e-10000000", which Fraction() would
    expand into a ten-million-digit integer) stops the example checker at once with a clear message."""
    import time

    example = _example_module()
    case = {"id": "rules/dempster/001", "operation": "dempster", "frame": "ab", "params": {},
            "inputs": {"m1": {"a": bad, "ab": "1/2"}, "m2": {"b": "1"}}, "expected": {"a": "1"}}
    doc = {"format": "ebf-vectors/1", "topic": "rules", "description": "x", "generator": "x", "seed": 0, "cases": [case]}
    (tmp_path / "rules.json").write_text(json.dumps(doc), encoding="utf-8")
    t0 = time.perf_counter()
    assert example.main([str(tmp_path)]) == 2
    assert time.perf_counter() - t0 < 1.0
    assert "not an exact rational" in capsys.readouterr().err
    with pytest.raises(example.VectorFormatError):
        example.rational(bad)
    assert example.rational("-3/7") == Fraction(-3, 7) and example.rational("12") == 12


# -- the README stays true to the files ---------------------------------------------------------------------------------------

def test_readme_worked_example_and_counts():
    import re

    text = (VECTORS / "README.md").read_text(encoding="utf-8")
    block = re.search(r"### A worked example\s+```json\n(.*?)```", text, re.S).group(1)
    example = json.loads(block)
    by_id = {c["id"]: c for c in CASES}
    assert by_id[example["id"]] == example
    same_inputs = {c["operation"]: c["expected"] for c in CASES if c["inputs"] == example["inputs"]}
    assert same_inputs["conjunctive"] == {"": "9/25", "a": "27/50", "ab": "3/50", "b": "1/25"}
    assert same_inputs["conflict_mass"] == "9/25"
    assert same_inputs["yager"] == {"a": "27/50", "ab": "21/50", "b": "1/25"}
    for topic in TOPICS:
        row = re.search(rf"^\| `{topic}\.json` \| (.*) \| (\d+) \|$", text, re.M)
        assert row, f"no row for {topic}.json in the README's table"
        assert int(row.group(2)) == len(DOCS[topic]["cases"]), topic
        listed = set(re.findall(r"`(\w+)`", row.group(1)))
        assert listed == {c["operation"] for c in DOCS[topic]["cases"]}, topic
