"""The laws of human movement measured on the control loops: the experiments of
`reactive-gest laws` (Fitts' law and pointing profiles, the two-thirds power law,
coarticulated via points, the rate check, the wrist's and fingers' timing), their
measures, report and plots. Apart from `reactive_gest.control`, which they drive: the
loops do not depend on them (nor on matplotlib)."""
