"""Who may lead a class: the instructor's key, its back-off and lockout, and the link token.

The instructor opens the private link printed at start (it carries a long random
token, so there is nothing to guess, and no student action can lock it out), or
types the key in the app. The key is compared in constant time; repeated wrong
keys slow down the tab *and the client address* that typed them, never anyone
else, and never the link.
"""

from __future__ import annotations

import hmac
import math
import secrets
from dataclasses import dataclass, field
from typing import NamedTuple

__all__ = [
    "ADDRESS_FAILURES_PER_MINUTE",
    "MAX_KEY_LENGTH",
    "MAX_LOCKOUT_S",
    "KeyGuard",
    "Login",
    "NotInstructor",
    "new_key",
    "new_token",
    "token_matches",
]

#: After the n-th consecutive wrong key, a tab (and its client address) waits
#: min(2**(n-1), 60) s before trying again.
MAX_LOCKOUT_S = 60.0
#: Wrong keys from one client address, in a sliding minute, before that address waits a
#: minute (a student opening fresh tabs does not reset it; other addresses are not touched).
ADDRESS_FAILURES_PER_MINUTE = 10
#: Longest key compared; anything longer is wrong without being compared (and not stored).
MAX_KEY_LENGTH = 256
#: The sliding window of :data:`ADDRESS_FAILURES_PER_MINUTE` (s).
_ADDRESS_WINDOW_S = 60.0


class Login(NamedTuple):
    """What a key typed in a tab gave.

    Attributes
    ----------
    ok : bool
        The key was right: the tab is an instructor now.
    kind : str
        ``"instructor"``, ``"wrong_key"``, ``"wait"`` (this tab or address is locked out
        for ``wait_s`` more seconds) or ``"address_locked"`` (too many wrong keys from
        the address in the last minute).
    wait_s : int
        Seconds left to wait, rounded up (0 unless ``kind == "wait"``).
    """

    ok: bool
    kind: str
    wait_s: int = 0


class NotInstructor(PermissionError):
    """An instructor action asked by a session that is not an instructor."""


def new_token() -> str:
    """Return the secret of the private instructor link: 256 random bits, URL-safe."""
    return secrets.token_urlsafe(32)


def token_matches(secret: str, given: object) -> bool:
    """Tell whether ``given`` is the private link's ``secret``.

    Parameters
    ----------
    secret : str
        The link's token.
    given : object
        What a client sent; anything but a text of at most :data:`MAX_KEY_LENGTH`
        characters is wrong without being compared.

    Returns
    -------
    bool
        True when they are equal, compared in constant time.
    """
    if not isinstance(given, str) or len(given) > MAX_KEY_LENGTH:
        return False
    return hmac.compare_digest(given.encode("utf-8"), secret.encode("utf-8"))


def new_key() -> str:
    """Return a fresh instructor key: 8 characters, easy to read aloud (no 0/O, 1/l)."""
    alphabet = "abcdefghjkmnpqrstuvwxyz23456789"
    return "".join(secrets.choice(alphabet) for _ in range(8))


@dataclass
class _Attempts:
    failures: int = 0
    locked_until: float = 0.0

    def fail(self, now: float) -> None:
        """Count a wrong key at ``now`` and lock out for 2**(n-1) s, at most a minute."""
        self.failures += 1
        self.locked_until = now + min(2.0 ** (self.failures - 1), MAX_LOCKOUT_S)


@dataclass
class KeyGuard:
    """The instructor's key and the wrong keys counted against each tab and address.

    Not thread-safe on its own: :class:`~app.classroom.membership.Classroom` calls it
    under its lock.
    """

    key: str
    _attempts: dict[int, _Attempts] = field(default_factory=dict)
    _address_failures: dict[str, list[float]] = field(default_factory=dict)
    _address_attempts: dict[str, _Attempts] = field(default_factory=dict)

    def try_key(self, client_id: int, peer: str, key: object, now: float) -> Login:
        """Check ``key`` typed in tab ``client_id`` from address ``peer`` at time ``now``.

        Parameters
        ----------
        client_id : int
            The tab.
        peer : str
            Its client address ("" when unknown: the tab then counts as its own address).
        key : object
            What was typed (anything but text is wrong).
        now : float
            The classroom's clock (s).

        Returns
        -------
        Login
            The verdict; a wrong key slows down this tab and its address, nobody else.
        """
        text = key.strip() if isinstance(key, str) else ""
        attempts = self._attempts.setdefault(client_id, _Attempts())
        address = peer or f"tab-{client_id}"
        by_address = self._address_attempts.setdefault(address, _Attempts())
        locked_until = max(attempts.locked_until, by_address.locked_until)
        if now < locked_until:
            return Login(False, "wait", max(1, math.ceil(locked_until - now)))
        recent = [t for t in self._address_failures.get(address, []) if now - t < _ADDRESS_WINDOW_S]
        self._address_failures[address] = recent
        if len(recent) >= ADDRESS_FAILURES_PER_MINUTE:
            return Login(False, "address_locked")
        ok = len(text) <= MAX_KEY_LENGTH and hmac.compare_digest(
            text.encode("utf-8"), self.key.encode("utf-8")
        )
        if ok:
            attempts.failures = 0
            return Login(True, "instructor")
        attempts.fail(now)
        by_address.fail(now)
        recent.append(now)
        return Login(False, "wrong_key")

    def forget(self, client_id: int) -> None:
        """Drop the wrong keys counted against tab ``client_id`` (its address keeps its own)."""
        self._attempts.pop(client_id, None)

    def tabs_counted(self) -> set[int]:
        """Return the tabs with wrong keys counted against them now."""
        return set(self._attempts)
