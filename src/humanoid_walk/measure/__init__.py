"""What is measured from the simulation: from the feet's contact sensors (`contact`), each foot's
wrench (world and sole frames) and CoP, the ZMP on a stated plane; the support polygon and the
signed margin (`support_polygon`); and two independent cross-checks of the ground wrench.

May import every stage before it (`world` .. `sim`).
"""
