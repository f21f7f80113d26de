"""Physics stages: small objects that each advance one effect of the scene.

A simulation holds only the stages its plan names (:mod:`simcontact.plan`): a frictionless
elastic scene has no friction or plasticity object at all.
"""
