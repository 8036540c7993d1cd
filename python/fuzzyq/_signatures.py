# SPDX-License-Identifier: MIT
"""Signatures for the extension's functions, which Python sees as builtins without one
(inspect.signature raises for them, and completion cannot offer their keywords): each is wrapped
in a Python function whose __signature__ is read from pybind11's own first docstring line, and
whose **options are the solve options' table (fuzzyq.solve_options(): the keywords the command
line's flags share), so that nothing is written twice."""
import ast
import functools
import inspect


def _signature_of(function, options=None):
    """The signature pybind11 wrote as the first line of `function`'s docstring; a **kwargs there
    becomes the keyword-only `options` (each defaulting to None) when they are given."""
    line = function.__doc__.splitlines()[0]
    tree = ast.parse(f"def {line}: pass")
    arguments = tree.body[0].args
    params = []

    def parameter(arg, kind, default):
        return inspect.Parameter(
            arg.arg, kind,
            default=inspect.Parameter.empty if default is None else ast.literal_eval(default),
            annotation=ast.unparse(arg.annotation) if arg.annotation else inspect.Parameter.empty)

    positional = arguments.posonlyargs + arguments.args
    defaults = [None] * (len(positional) - len(arguments.defaults)) + list(arguments.defaults)
    for arg, default in zip(positional, defaults):
        params.append(parameter(arg, inspect.Parameter.POSITIONAL_OR_KEYWORD, default))
    # Keyword-only ones (after a bare *): kw_defaults holds None (the AST's, not a default of
    # None, which is a Constant node) where there is no default.
    for arg, default in zip(arguments.kwonlyargs, arguments.kw_defaults):
        params.append(parameter(arg, inspect.Parameter.KEYWORD_ONLY, default))
    if arguments.kwarg is not None:
        if options is not None:
            params += [inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=None)
                       for name in options]
        else:
            params.append(inspect.Parameter(arguments.kwarg.arg, inspect.Parameter.VAR_KEYWORD))
    returns = tree.body[0].returns
    return inspect.Signature(
        params, return_annotation=ast.unparse(returns) if returns else inspect.Signature.empty)


def with_signature(function, options=None):
    """`function` behind a Python function that has its signature (see _signature_of)."""
    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        return function(*args, **kwargs)

    wrapper.__signature__ = _signature_of(function, options)
    return wrapper
