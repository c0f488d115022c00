#!/usr/bin/python3
"""Peer measurement: the PEC Maxwell cavity in FEniCSx (dolfinx 0.5.x).

The same problem as `dec maxwell cavity --star galerkin`: lowest-order Nedelec
(N1curl, degree 1) on a tetrahedral mesh read from a Medit .mesh file,
stiffness inner(curl u, curl v) dx, mass inner(u, v) dx, tangential E = 0 on
every exterior facet. Prints one JSON line.

Usage:
    /usr/bin/python3 fenicsx_cavity.py MESH.mesh [--modes 11] [--target 35]
        [--shift SIGMA] [--tol 1e-12]

--shift is the sigma of the Sylvester inertia count of A - sigma B (MUMPS
LDL^T); give the one `dec maxwell cavity --json` reports in
spectra[].inertia.shift to count at the same point. Without it the count is
done at the midpoint of the last wanted and the next computed eigenvalue.
"""
import argparse
import json
import math
import sys
import time

t_start = time.perf_counter()

import numpy as np
from mpi4py import MPI
from petsc4py import PETSc
from slepc4py import SLEPc

import ufl
import dolfinx
import dolfinx.fem.petsc
from dolfinx import fem, mesh as dmesh

t_import = time.perf_counter()


def read_medit(path):
    """Vertices (x y z ref) and Tetrahedra (a b c d ref, 1-based) of a Medit file."""
    with open(path) as f:
        tokens = f.read().split()
    pts = cells = None
    i = 0
    while i < len(tokens):
        key = tokens[i]
        if key == "Vertices":
            n = int(tokens[i + 1])
            a = np.array(tokens[i + 2:i + 2 + 4 * n], dtype=np.float64).reshape(n, 4)
            pts = a[:, :3].copy()
            i += 2 + 4 * n
        elif key == "Tetrahedra":
            n = int(tokens[i + 1])
            a = np.array(tokens[i + 2:i + 2 + 5 * n], dtype=np.int64).reshape(n, 5)
            cells = a[:, :4] - 1
            i += 2 + 5 * n
        elif key in ("Edges", "Triangles", "Quadrilaterals", "Hexahedra"):
            per = {"Edges": 3, "Triangles": 4, "Quadrilaterals": 5, "Hexahedra": 9}[key]
            n = int(tokens[i + 1])
            i += 2 + per * n
        else:
            i += 1
    if pts is None or cells is None:
        raise SystemExit(f"{path}: no Vertices or no Tetrahedra")
    return pts, cells


def exact_cube(count):
    """The first `count` exact omega^2 of the unit cube, pi^2 (m^2+n^2+p^2), with multiplicity."""
    vals = []
    for m in range(0, 8):
        for n in range(0, 8):
            for p in range(0, 8):
                nz = (m > 0) + (n > 0) + (p > 0)
                if nz < 2:
                    continue
                # (m,n,p) all nonzero: two polarisations (TE and TM); two nonzero: one
                mult = 2 if nz == 3 else 1
                vals += [math.pi ** 2 * (m * m + n * n + p * p)] * mult
    vals.sort()
    return vals[:count]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("--modes", type=int, default=11)
    ap.add_argument("--target", type=float, default=35.0,
                    help="shift-and-invert target (default 35: the 11 wanted modes of the unit cube "
                         "are nearer to it than the gradient null space at 0 and the 12th mode)")
    ap.add_argument("--extra", type=int, default=1,
                    help="eigenpairs asked beyond --modes (default 1: the next one sets the default shift)")
    ap.add_argument("--shift", type=float, default=None)
    ap.add_argument("--tol", type=float, default=1e-12)
    args = ap.parse_args()

    comm = MPI.COMM_WORLD
    t0 = time.perf_counter()
    pts, cells = read_medit(args.mesh)
    t_read = time.perf_counter()
    domain = ufl.Mesh(ufl.VectorElement("Lagrange", "tetrahedron", 1))
    msh = dmesh.create_mesh(comm, cells, pts, domain)
    t_mesh = time.perf_counter()

    V = fem.FunctionSpace(msh, ("N1curl", 1))
    u, v = ufl.TrialFunction(V), ufl.TestFunction(V)
    a = fem.form(ufl.inner(ufl.curl(u), ufl.curl(v)) * ufl.dx)
    b = fem.form(ufl.inner(u, v) * ufl.dx)

    tdim = msh.topology.dim
    msh.topology.create_connectivity(tdim - 1, tdim)
    facets = dmesh.exterior_facet_indices(msh.topology)
    bdofs = fem.locate_dofs_topological(V, tdim - 1, facets)
    zero = fem.Function(V)
    zero.x.array[:] = 0.0
    bc = fem.dirichletbc(zero, bdofs)

    A = dolfinx.fem.petsc.assemble_matrix(a, bcs=[bc], diagonal=1.0)
    A.assemble()
    B = dolfinx.fem.petsc.assemble_matrix(b, bcs=[bc], diagonal=0.0)
    B.assemble()
    t_asm = time.perf_counter()
    ndofs = V.dofmap.index_map.size_global * V.dofmap.index_map_bs

    # Eigensolve: Krylov-Schur, shift-and-invert at the target, MUMPS LDL^T of A - target B.
    nev = args.modes + args.extra
    eps = SLEPc.EPS().create(comm)
    eps.setOperators(A, B)
    eps.setProblemType(SLEPc.EPS.ProblemType.GHEP)
    eps.setType(SLEPc.EPS.Type.KRYLOVSCHUR)
    eps.setDimensions(nev=nev)
    eps.setTolerances(tol=args.tol, max_it=1000)
    eps.setTarget(args.target)
    eps.setWhichEigenpairs(SLEPc.EPS.Which.TARGET_MAGNITUDE)
    st = eps.getST()
    st.setType(SLEPc.ST.Type.SINVERT)
    ksp = st.getKSP()
    ksp.setType(PETSc.KSP.Type.PREONLY)
    pc = ksp.getPC()
    pc.setType(PETSc.PC.Type.CHOLESKY)
    pc.setFactorSolverType("mumps")
    eps.setFromOptions()
    eps.solve()
    t_eig = time.perf_counter()

    nconv = eps.getConverged()
    its = eps.getIterationNumber()
    ncv = eps.getDimensions()[1]
    vals, resid = [], []
    vr = A.createVecRight()
    for i in range(nconv):
        lam = eps.getEigenpair(i, vr).real
        vals.append(lam)
        resid.append(eps.computeError(i, SLEPc.EPS.ErrorType.RELATIVE))
    order = np.argsort(vals)
    vals = [vals[i] for i in order]
    resid = [resid[i] for i in order]
    nonzero = [(l, r) for l, r in zip(vals, resid) if abs(l) > 1e-6]
    zeros_found = len(vals) - len(nonzero)
    wanted = [l for l, _ in nonzero[:args.modes]]
    wanted_res = [r for _, r in nonzero[:args.modes]]
    nxt = nonzero[args.modes][0] if len(nonzero) > args.modes else None

    # Inertia: MUMPS LDL^T of A - sigma B (ICNTL(13)=1, ICNTL(24)=1), negative pivots.
    sigma = args.shift
    if sigma is None and nxt is not None and wanted:
        sigma = 0.5 * (wanted[-1] + nxt)
    inertia = None
    t_in0 = time.perf_counter()
    if sigma is not None:
        S = A.duplicate(copy=True)
        S.axpy(-sigma, B, structure=PETSc.Mat.Structure.SAME_NONZERO_PATTERN)
        S.setOption(PETSc.Mat.Option.SYMMETRIC, True)
        kspi = PETSc.KSP().create(comm)
        kspi.setOperators(S)
        kspi.setType(PETSc.KSP.Type.PREONLY)
        pci = kspi.getPC()
        pci.setType(PETSc.PC.Type.CHOLESKY)
        pci.setFactorSolverType("mumps")
        pci.setFactorSetUpSolverType()
        F = pci.getFactorMatrix()
        F.setMumpsIcntl(13, 1)
        F.setMumpsIcntl(24, 1)
        pci.setUp()
        neg, nul, pos = F.getInertia()
        inertia = {"shift": sigma, "negative": int(neg), "zero": int(nul), "positive": int(pos)}
    t_in1 = time.perf_counter()

    exact = exact_cube(args.modes)
    rel = [abs(l - e) / e for l, e in zip(wanted, exact)]
    out = {
        "peer": "fenicsx",
        "dolfinx": dolfinx.__version__,
        "petsc": ".".join(map(str, PETSc.Sys.getVersion())),
        "slepc": ".".join(map(str, SLEPc.Sys.getVersion())),
        "mpi_ranks": comm.size,
        "mesh": args.mesh,
        "vertices": int(pts.shape[0]),
        "cells": int(cells.shape[0]),
        "dofs": int(ndofs),
        "boundary_dofs": int(len(bdofs)),
        "eps": {"type": "krylovschur", "st": "sinvert", "which": "target_magnitude",
                "target": args.target, "nev": nev, "ncv": int(ncv), "tol": args.tol,
                "problem": "ghep", "ksp": "preonly", "pc": "cholesky/mumps",
                "converged": int(nconv), "iterations": int(its),
                "zero_eigenvalues_dropped": int(zeros_found)},
        "omega2": wanted,
        "next_omega2": nxt,
        "residuals": wanted_res,
        "exact": exact,
        "relative_error": rel,
        "inertia": inertia,
        "seconds": {
            "import": t_import - t_start,
            "read": t_read - t0,
            "mesh": t_mesh - t_read,
            "assembly": t_asm - t_mesh,
            "mesh_and_assembly": t_asm - t0,
            "eigensolve": t_eig - t_asm,
            "inertia": t_in1 - t_in0,
            "total": time.perf_counter() - t_start,
        },
    }
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
