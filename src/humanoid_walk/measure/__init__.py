"""What is measured from the simulation: the ZMP and the CoPs from the contact forces, the support
polygon and the signed margin, and two independent cross-checks of the ground wrench.

May import every stage before it (`robot` .. `sim`).
"""
