"""stickslip_tools: plots and the reproduction report for stickslip.

Pure Python on numpy, h5py and matplotlib (pinned in requirements.txt).

  python -m stickslip_tools.report DIR        DIR/manifest.json -> DIR/report.md + PNGs
  python -m stickslip_tools.plot FILE.h5      phase portraits of one trajectory file
                                              (a section or bifurcation file is handed
                                              to the two entry points below)
  python -m stickslip_tools.plot_bifurcation FILE.h5   a bifurcation diagram (Fig. 5)
  python -m stickslip_tools.plot_section FILE.h5       section points, (X1, X2) and (X1, V2)
  python -m stickslip_tools.plot_lyapmap FILE.h5       maps of lambda_max and of the number of
                                                       positive exponents (lyapunov-sweep)

Modules: classify (the motion classifier), trajio (reading trajectory files),
plotting (phase portraits), atomic (write-then-rename), scenes (the scene
kinds a report knows), report and plot (the two entry points), _cli (what
the entry points share: options, messages, exit statuses); for Poincare
sections: sectionio (reading bifurcation and section files), section_classify
(fixed point / period k / quasi-periodic / chaotic), bifplot (their figures),
scenes_bifurcation (the "bifurcation" and "sections" kinds), plot_bifurcation
and plot_section (entry points).
"""

__version__ = "0.1.0"

# Exit statuses, the same as the C command line's where they overlap.
EXIT_OK = 0
EXIT_USAGE = 2      # bad usage or input; the message names the input
EXIT_OUTPUT = 4     # an output could not be written
