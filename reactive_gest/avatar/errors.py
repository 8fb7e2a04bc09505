"""The one error the avatar raises for a bad description or an unknown name."""

from __future__ import annotations


class AvatarError(ValueError):
    """A malformed avatar file or a query naming something the avatar does not have.

    The message names the file and the element (``signer.urdf: joint 'x': ...``) so
    that a user can find the mistake without a traceback.
    """
