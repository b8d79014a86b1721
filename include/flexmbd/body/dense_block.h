#pragma once

#include <deal.II/lac/full_matrix.h>

#include <vector>

namespace flexmbd
{
  /** A dense block of the tangent over a few DoFs of the model: a condensed body's mass and
   *  stiffness over the DoFs that carry its coordinates (a rigid body's masters, a
   *  substructure's carriers). */
  struct DenseBlock
  {
    std::vector<unsigned int>  dofs;
    dealii::FullMatrix<double> values;
  };
} // namespace flexmbd
