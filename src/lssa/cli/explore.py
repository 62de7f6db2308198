"""``lssa explore DESIGN``: the design explorer in the browser (:mod:`lssa.design.explore`)."""

from __future__ import annotations

import ipaddress

import click

from ..errors import InputError
from ._common import flush_notes, output_option, overwrite_option, parse_values, warn

_MISSING = "lssa: error: lssa explore needs panel: pip install 'lssa[explore]'"


def _check_address(address: str) -> bool:
    """True for a loopback address (this machine only); InputError for a malformed one."""
    if address == "localhost":
        return True
    try:
        return ipaddress.ip_address(address).is_loopback
    except ValueError:
        raise InputError(f"{address!r}: not an IP address (e.g. 127.0.0.1)", where="--address") from None


def _check_port(address: str, port: int) -> None:
    """InputError when `port` cannot be bound on `address` (taken, or not this machine's address)."""
    import socket

    family = socket.AF_INET6 if ":" in address else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as the server's own socket
        try:
            probe.bind((address, port))
        except OSError as exc:
            raise InputError(
                f"cannot listen there ({exc.strerror or exc})", where=f"{address}:{port}"
            ) from None


@click.command("explore")
@click.argument("design", metavar="DESIGN")
@output_option(
    help="The design file (.toml) the page's button writes; the page cannot choose another. "
    "Without it the page cannot write.",
    default=None,
)
@overwrite_option
@click.option(
    "-p",
    "--pressure",
    "pressure",
    metavar="P",
    default="125 kPa",
    show_default=True,
    help="The pressure the page opens at ('125 kPa', '1.25 bar'; bare numbers in kPa), 0-300 kPa.",
)
@click.option(
    "--address",
    default="127.0.0.1",
    show_default=True,
    help="The interface to bind. Anything but a loopback address lets other machines reach the page.",
)
@click.option("--port", type=click.IntRange(1, 65535), default=5006, show_default=True, help="The TCP port.")
@click.option("--show", is_flag=True, help="Open the page in the default web browser.")
@click.option(
    "--surrogate",
    "surrogate",
    metavar="MODEL.json",
    default=None,
    help="A stiffness surrogate of lssa surrogate (DIR/model.json) over a space around DESIGN: FK(y) "
    "follows the sliders of its parameters, with a band of ± 2 sd of its FK.",
)
def explore(design, output, overwrite, pressure, address, port, show, surrogate):
    """A local web page over DESIGN: sliders for its geometry, wall, ties and pressure; the force
    curve (Eq. 14), blocked force, extension limit and half-section follow them; a button writes
    the design file to --output.

    Without --surrogate the stiffness force FK(y) stays the design's polynomial: the page and the
    written file say so. With --surrogate MODEL.json FK(y) is the surrogate's for the design on the
    page, the curve has its band (± 2 sd of FK) and each number its ±, and the page says when the
    design is outside the sampled space. Stop the server with Ctrl-C.

    \b
    Example:
      lssa explore paper -o my-sleeve.toml       # then open http://127.0.0.1:5006/
      lssa explore my-sleeve.toml -o my-sleeve.toml --overwrite -p 150kPa
      lssa explore paper --surrogate out/surrogate/model.json
    """
    from ..io.design import load_actuator

    actuator = load_actuator(design)
    (p,) = parse_values([pressure], "pressure", "kPa", "--pressure")
    loopback = _check_address(address)
    if output is not None and not str(output).lower().endswith(".toml"):
        raise InputError("a design file is written as .toml", where=f"--output {output}")
    import importlib.util

    if importlib.util.find_spec("panel") is None:  # the extra, checked before anything is served
        click.echo(_MISSING, err=True)
        raise SystemExit(2)
    from ..design import explore as explorer

    explorer.controls(actuator, p)  # an out-of-range pressure or an array design refused here
    model = None if surrogate is None else explorer.open_surrogate(surrogate, actuator)
    target = explorer.SaveTarget(output, overwrite=overwrite)
    flush_notes()
    if not loopback:
        warn(f"--address {address}: the explorer is reachable from other machines on this network")
    _check_port(address, port)
    fk = "" if model is None else f", FK from the surrogate {surrogate}"
    click.echo(
        f"lssa explore: http://{address}:{port}/ ({design}{fk}; writes {target.path or 'nothing: no --output'}); "
        "Ctrl-C stops",
        err=True,
    )
    try:
        explorer.serve(
            actuator, str(design), target, pressure=p, address=address, port=port, show=show, surrogate=model
        )
    except OSError as exc:  # the port taken, or an address this machine does not have
        raise InputError(f"cannot listen there ({exc.strerror or exc})", where=f"{address}:{port}") from None
