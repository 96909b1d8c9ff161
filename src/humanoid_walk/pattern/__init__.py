"""Pattern generators on the discrete LIPM: the paper's design (Ackermann pole placement with one
pole cancelling the stable zero, PZCSA and advanced PZCSA feedforward, eq. 9-14), Kajita's
preview control, ZPETC, and PlaCo's generator as an adapter, all behind the `PatternGenerator`
protocol (streaming `step`, batched `run_profile`, `replan`).

May import `world`, `robot` and `plan`.
"""
