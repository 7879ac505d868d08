"""in.triaxial's contact law (PFC rolling-resistance linear, doc/rrlinear.md) and its mapping onto YADE's
CohFrictMat / Ip2_CohFrictMat_CohFrictMat_CohFrictPhys / Law2_ScGeom6D_CohFrictPhys_CohesionMoment.
Plain python3 (no YADE): used by triaxial_yade.py and check_law.py, and importable anywhere.

Ours, for a contact of radii R1, R2 (Emod, kratio, fric, rfric of in.triaxial):
    kn = pi min(R1, R2)^2 Emod / (R1 + R2),  ks = kn / kratio,  |Fs| <= fric Fn
    Rbar = R1 R2 / (R1 + R2),  kr = ks Rbar^2,  |M| <= rfric Rbar Fn
YADE 2023.02a's Ip2 rules (E, nu, alphaKr, etaRoll of the material; same material on both sides):
    kn = 2 E R1 R2 / (R1 + R2),  ks = nu kn,  kr = alphaKr R1 R2 ks,  |M| <= etaRoll min(R1, R2) Fn
yade_material_parameters() makes the two agree for equal radii; for unequal radii YADE's rules differ (ratios in
yade_rule_over_ours()), so triaxial_yade.py writes ours into every contact's physics (kn, ks, kr, maxRollPl).
"""
import math

DEFAULTS = {'emod': 2.5e7, 'kratio': 2.0, 'fric': 0.65, 'rfric': 0.2}


def ours(r1, r2, emod=DEFAULTS['emod'], kratio=DEFAULTS['kratio'], rfric=DEFAULTS['rfric']):
    """kn [N/m], ks [N/m], kr [N m/rad], moment-limit factor rfric*Rbar [m] of in.triaxial's law"""
    kn = math.pi * min(r1, r2) ** 2 * emod / (r1 + r2)
    ks = kn / kratio
    rbar = r1 * r2 / (r1 + r2)
    return kn, ks, ks * rbar * rbar, rfric * rbar


def yade_material_parameters(emod=DEFAULTS['emod'], kratio=DEFAULTS['kratio'], fric=DEFAULTS['fric'],
                             rfric=DEFAULTS['rfric']):
    """CohFrictMat parameters that give ours for two equal spheres (the median pair)"""
    return {'young': math.pi * emod / 2.0, 'poisson': 1.0 / kratio, 'frictionAngle': math.atan(fric),
            'alphaKr': 0.25, 'alphaKtw': 0.0, 'etaRoll': rfric / 2.0, 'etaTwist': -1.0}


def yade_rule(r1, r2, emod=DEFAULTS['emod'], kratio=DEFAULTS['kratio'], rfric=DEFAULTS['rfric']):
    """kn, ks, kr, moment-limit factor that YADE's own Ip2 rules give with yade_material_parameters()"""
    p = yade_material_parameters(emod, kratio, 0.0, rfric)
    kn = 2.0 * p['young'] * r1 * r2 / (r1 + r2)
    ks = p['poisson'] * kn
    return kn, ks, p['alphaKr'] * r1 * r2 * ks, p['etaRoll'] * min(r1, r2)


def yade_rule_over_ours(r1, r2):
    """ratios YADE rule / ours of kn, ks, kr and the moment limit (functions of R_max / R_min only):
    rho = Rmax / Rmin: kn, ks: rho;  kr: rho (1 + rho)^2 / (4 rho) = (1 + rho)^2 / 4;  limit: (1 + rho) / (2 rho)"""
    y, o = yade_rule(r1, r2), ours(r1, r2)
    return tuple(a / b for a, b in zip(y, o))


MARK = -1.0   # CohFrictPhys.unpMax of a contact given ours (unused by a fragile, cohesionless contact)


def apply_ours(phys, r1, r2, emod=DEFAULTS['emod'], kratio=DEFAULTS['kratio'], rfric=DEFAULTS['rfric']):
    """Write ours into a CohFrictPhys made by YADE's Ip2 (duck-typed: any object with its attributes).
    The forces it already carries (a contact is found at most a few steps after it formed) are scaled with
    the stiffness: exact for an elastic history, and the limits are applied again by the law at the next step.
    Marks the contact (phys.unpMax = MARK)."""
    kn, ks, kr, mlim = ours(r1, r2, emod, kratio, rfric)
    f = kn / phys.kn
    phys.normalForce = phys.normalForce * f
    phys.shearForce = phys.shearForce * f
    if phys.kr > 0:
        phys.moment_bending = phys.moment_bending * (kr / phys.kr)
    phys.kn, phys.ks, phys.kr, phys.maxRollPl = kn, ks, kr, mlim
    phys.unpMax = MARK


if __name__ == '__main__':
    for rho in (1.0, 1.25, 1.5, 2.0, 3.0, 4.2):
        print('Rmax/Rmin %.2f: YADE rule / ours: kn %.3f, ks %.3f, kr %.3f, moment limit %.3f' %
              ((rho,) + yade_rule_over_ours(1e-3, rho * 1e-3)))
