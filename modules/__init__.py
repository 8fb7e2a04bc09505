"""Reactive modules built on the framework (RTC, SMS, pose, recorder, gateway).

Installed as ``reactive_gest.modules``; the modules arrive with the runtime.
"""
