#pragma once

#include <deal.II/lac/vector.h>

#include <flexmbd/base/field_vector.h>

#include <map>
#include <string>
#include <vector>

namespace flexmbd
{
  /**
   * The complete state of a run at one time (doc/outputs.md, "Checkpoints and restart"): named
   * arrays of numbers and named texts, each part of the run (time loop, integrator, outputs)
   * writing its own under its own prefix ("loop/", "implicit/", "history/"). Numbers are kept as
   * the doubles they are, so a restart continues bit for bit. Stored as HDF5, one dataset per
   * array, so `h5dump` shows what a checkpoint holds.
   *
   * A checkpoint file is written whole to a temporary name, flushed to the disk (fsync) and
   * renamed, so a crash while writing leaves the previous checkpoints intact; the newest two
   * are kept.
   */
  class Checkpoint
  {
  public:
    void
    put(const std::string &name, const std::vector<double> &values);
    void
    put(const std::string &name, const dealii::Vector<double> &values);
    /** Collective: the distributed field in global DoF order (gathered on every rank). */
    void
    put(const std::string &name, const FieldVector &values);
    void
    put(const std::string &name, double value);
    void
    put_text(const std::string &name, const std::string &text);

    /** Add every array and text of @p other (replacing those of the same name). */
    void
    merge(const Checkpoint &other);

    bool
    has(const std::string &name) const;
    /** The array @p name; a missing one is an InputError naming it and the file. */
    const std::vector<double> &
    get(const std::string &name) const;
    void
    get(const std::string &name, dealii::Vector<double> &values) const;
    /** Into @p values, which has the model's layout: its owned entries; an InputError when
     *  the sizes differ. */
    void
    get(const std::string &name, FieldVector &values) const;
    double
    number(const std::string &name) const;
    /** The text @p name ("" when there is none). */
    std::string
    text(const std::string &name) const;

    /**
     * Write to @p directory/checkpoints/checkpoint-<sequence>.h5 and remove all but the newest
     * two there; returns the file written. Collective over MPI_COMM_WORLD: rank 0 writes
     * (every rank holds the same checkpoint), and a failure there is every rank's.
     */
    std::string
    write(const std::string &directory, unsigned long sequence) const;

    /**
     * Remove the checkpoint files of @p directory/checkpoints: a run that starts afresh
     * (without --restart) replaces the history they belong to, and an older run's files, with
     * higher sequence numbers, would otherwise be taken as the newest (and keep the new run's
     * own from being kept). Collective over MPI_COMM_WORLD: rank 0 removes.
     */
    static void
    discard_all(const std::string &directory);

    /** The newest checkpoint file in @p directory/checkpoints ("" when there is none). */
    static std::string
    newest(const std::string &directory);

    /** Read @p file; a file that is not a flexmbd checkpoint is an InputError naming it. */
    static Checkpoint
    read(const std::string &file);

    /** The file it was read from ("" when built in memory). */
    const std::string &
    file() const
    {
      return source;
    }

  private:
    std::string
    write_file(const std::string &directory, unsigned long sequence) const;

    std::map<std::string, std::vector<double>> arrays;
    std::map<std::string, std::string>         texts;
    std::string                                source;
  };
} // namespace flexmbd
