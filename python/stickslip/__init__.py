"""stickslip (skeleton)"""
from ._core import __version__, library_version
