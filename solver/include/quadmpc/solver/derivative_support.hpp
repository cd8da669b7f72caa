#pragma once
// Where cost derivatives Lx, Lu, Lxx, Luu, Lxu can be nonzero. Residuals declare it (their
// Gauss-Newton products write inside it only, the rest of a term's CostData stays zero from its
// construction) so that CostSum adds only those parts; a cost sum reports the union it wrote, so
// that a knot scaling the sums (Euler: cost rate · dt) copies only those parts too.

namespace quadmpc::solver {

struct DerivativeSupport {
  int x_block = 0;          // Lx, Lxx: their leading x_block entries / x_block × x_block block
  bool x_diagonal = false;  // and Lx, Lxx's diagonal beyond x_block
  bool u = false;           // Lu, Luu
  bool u_diagonal = false;  // Luu is diagonal (with u)
  bool xu = false;          // Lxu

  // Anywhere, for derivatives of size ndx.
  static DerivativeSupport all(int ndx) {
    DerivativeSupport s;
    s.x_block = ndx;
    s.u = true;
    s.xu = true;
    return s;
  }
  bool operator==(const DerivativeSupport&) const = default;
};

}  // namespace quadmpc::solver
