"""Gestures written for the tests (not the examples): each arm alone, both together, with
hand shapes and orientations of both frames, so that every chain moves."""

from __future__ import annotations

ONE_ARM = """
begin gesture Reach
  parbegin elementary-gesture {arm}
    begin seq-gestem
      pointing(point(forward-up, medial))
      pointing(point(forward-down, distal))
    end seq-gestem
    begin seq-gestem
      configuration(fist)
      configuration(spread)
    end seq-gestem
    begin seq-gestem
      orientation(down, forward, absolute)
      orientation(left, forward, relative)
    end seq-gestem
  parend elementary-gesture
end gesture
"""

BOTH = """
begin gesture Both
  parbegin elementary-gesture right-arm
    begin seq-gestem
      pointing(point(right-forward, medial))
    end seq-gestem
    begin seq-gestem
      configuration(angle)
    end seq-gestem
  parend elementary-gesture
  parbegin elementary-gesture left-arm
    begin seq-gestem
      pointing(point(left-forward, medial))
    end seq-gestem
    begin seq-gestem
      configuration(hook)
    end seq-gestem
    begin seq-gestem
      orientation(up, forward, absolute)
    end seq-gestem
  parend elementary-gesture
end gesture
"""

#: Contacts with the body, where the hand stops close to the skin and comes back from
#: there (a held arm crept back to rest for seconds).
TOUCH = """
begin gesture Touch
  parbegin elementary-gesture {arm}
    begin seq-gestem
      pointing(point(contact, chest))
    end seq-gestem
    begin seq-gestem
      configuration(fist, f-spread(index))
    end seq-gestem
  parend elementary-gesture
end gesture
"""

CASES = {
    "right arm": ONE_ARM.format(arm="right-arm"),
    "left arm": ONE_ARM.format(arm="left-arm"),
    "both arms": BOTH,
    "right contacts": TOUCH.format(arm="right-arm"),
    "left contacts": TOUCH.format(arm="left-arm"),
}
