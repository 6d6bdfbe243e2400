"""Every public function and class has numpydoc sections and type annotations (issue 9).

The check itself is ``tools/check_api_docs.py`` (also runnable by hand on a module prefix).
"""

import importlib.util
import pathlib

TOOL = pathlib.Path(__file__).resolve().parents[1] / "tools" / "check_api_docs.py"


def _tool():
    spec = importlib.util.spec_from_file_location("check_api_docs", TOOL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_every_public_callable_is_documented_and_annotated():
    tool = _tool()
    objects = tool.public_objects()
    assert len(objects) > 250  # the check sees the whole namespace, subpackages included
    bad = {qual: tool.problems(obj) for qual, obj in objects if tool.problems(obj)}
    assert not bad, bad


def test_the_check_finds_what_is_missing():
    tool = _tool()

    def undocumented(x, y=1):
        return x

    def documented(x: int) -> int:
        """Double.

        Parameters
        ----------
        x : int

        Returns
        -------
        int
        """
        return 2 * x

    assert set(tool.problems(undocumented)) == {"no docstring"}
    assert tool.problems(documented) == []
    documented.__doc__ = documented.__doc__.replace("Returns\n        -------\n        int\n", "")
    assert tool.problems(documented) == ["no Returns section"]
