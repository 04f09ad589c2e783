"""Pure batched numpy kernels of the walking method (no esper, no hidden state).

Every array argument's leading axes batch walkers (and legs); names carry
their space (``_ws`` world, ``_wf`` walker frame, ``_ms`` model rest space).
"""
