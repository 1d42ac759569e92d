"""neuroshard: an event-driven spiking-network simulator, its C++ engine driven from Python.

The engine and the models are here (Partition, the model classes, the connectivity descriptions,
TraceStdp, normalise_incoming, the monitors); the place-recognition pipeline is
neuroshard.ensemble and the fixed-point hardware layer neuroshard.hw. State and results come
back as numpy arrays, views of the simulation's own storage where its layout allows.
"""
from . import _neuroshard
from ._neuroshard import (
    AllToAllButSelf,
    ConfigError,
    DataError,
    Dense,
    Error,
    FirstSpikeMonitor,
    Integration,
    LifCond,
    LifCondAdaptive,
    LifCondAdaptivePopulation,
    LifCondPopulation,
    LifCurr,
    LifCurrPopulation,
    MatrixProjection,
    ModelFileError,
    OneToOne,
    ParameterError,
    Partition,
    PoissonSource,
    PoissonSourcePopulation,
    Population,
    PreTermSign,
    ProfileError,
    Projection,
    Sparse,
    SpikeCountMonitor,
    SpikeListSource,
    SpikeListSourcePopulation,
    SpikeRasterMonitor,
    StateTraceMonitor,
    StaticWeights,
    SynapseMatrix,
    TraceStdp,
    TraceStdpProjection,
    __version__,
    incoming_sum,
    normalise_incoming,
)
from . import ensemble, hw

__all__ = [name for name in dir() if not name.startswith("_")] + ["__version__"]
