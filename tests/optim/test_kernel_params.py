"""Each kernel unpacks its parameter vector into locals named exactly as its spec's parameters
(the names users give, the docs list, and the kernel reads), in the spec's order."""

from __future__ import annotations

import ast
import inspect
import textwrap

import pytest

from eosma.optim import algorithm_names, get_algorithm


def unpacked_names(kernel) -> list[str | None]:
    """The local each ``params[k]`` of the kernel's text is first assigned to, by k."""
    tree = ast.parse(textwrap.dedent(inspect.getsource(kernel.py_func)))
    names: dict[int, str] = {}
    for node in ast.walk(tree):
        if not isinstance(node, ast.Assign):
            continue
        target = node.targets[0]
        targets = target.elts if isinstance(target, ast.Tuple) else [target]
        values = node.value.elts if isinstance(node.value, ast.Tuple) else [node.value]
        for name, value in zip(targets, values, strict=False):
            for sub in ast.walk(value):
                if (isinstance(name, ast.Name) and isinstance(sub, ast.Subscript)
                        and isinstance(sub.value, ast.Name) and sub.value.id == "params"
                        and isinstance(sub.slice, ast.Constant)):
                    names.setdefault(sub.slice.value, name.id)
    return [names.get(k) for k in range(max(names) + 1)] if names else []


@pytest.mark.parametrize("name", algorithm_names(builtin=True))
def test_kernel_locals_carry_the_spec_names(name):
    spec = get_algorithm(name)
    assert unpacked_names(spec.kernel) == list(spec.params)


def test_the_check_reads_names_and_order():
    from numba import njit

    @njit
    def kernel(problem, lb, ub, X, max_iter, max_nfev, target, rng, params):
        sf_lo, q = params[0], int(params[1])
        return sf_lo + q

    assert unpacked_names(kernel) == ["sf_lo", "q"]
