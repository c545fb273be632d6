# cython: boundscheck=False, wraparound=False, cdivision=True
"""stickslip._core: the engine (libstickslip's layers linked in)."""

cdef extern from "stickslip/stickslip.h":
    const char *ss_version()
    const char *SS_VERSION_STRING

__version__ = SS_VERSION_STRING.decode()

def library_version():
    return ss_version().decode()
