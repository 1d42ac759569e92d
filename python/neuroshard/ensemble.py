"""Place recognition: protocol configurations, the staged pipeline, trained experts."""
from ._neuroshard import LifCond, LifCondAdaptive, OneToOne, AllToAllButSelf, Dense, Partition, PoissonSource
from ._neuroshard import TraceStdp, ParameterError
from ._neuroshard.ensemble import (
    NO_FIRST_SPIKE,
    UNASSIGNED,
    ExpertConfig,
    ExpertModel,
    Pass,
    ProtocolConfig,
    VprPipeline,
    initial_expert,
    input_rates,
    load_expert,
    load_protocol_config,
    parse_protocol_config,
    preprocess_image,
    presentation_steps,
    rates_hz,
    respond,
    save_expert,
    test_time_model,
    train_expert,
)

__all__ = [
    "NO_FIRST_SPIKE",
    "UNASSIGNED",
    "ExpertConfig",
    "ExpertModel",
    "Pass",
    "ProtocolConfig",
    "VprPipeline",
    "expert_partition",
    "initial_expert",
    "input_rates",
    "load_expert",
    "load_protocol_config",
    "parse_protocol_config",
    "preprocess_image",
    "presentation_steps",
    "rates_hz",
    "respond",
    "save_expert",
    "test_time_model",
    "train_expert",
]


def expert_partition(config, model, pass_=Pass.Query):
    """A Partition holding one expert, built as the pipeline builds it for that pass.

    config: the ExpertConfig (or a ProtocolConfig) the expert was made with; model: an
    ExpertModel (load_expert reads one from its file). The partition has the populations
    'input' (PoissonSource), 'exc' (LifCondAdaptive) and 'inh' (LifCond); its projections are
    input -> exc (Dense, per-synapse delays, TraceStdp), exc -> inh (OneToOne) and inh -> exc
    (AllToAllButSelf). Its seed and key are those of the pipeline's network for the pass, so
    the same presentations give the same spikes as respond(). For the record and query passes
    the model is first taken as it answers (test_time_model). Nothing has run yet: the pipeline
    starts every pass with a rest of config.initial_rest_ms (learning only in training).
    """
    config = getattr(config, "expert", config)
    if config.query_mode != "exact" and pass_ != Pass.Train:
        raise ParameterError(
            f"expert_partition: query mode '{config.query_mode}' answers through the expected input drive, "
            "which is C++ only; use respond(), or a configuration with query_mode 'exact'"
        )
    if pass_ != Pass.Train:
        model = test_time_model(config, model)
    partition = Partition(
        config.dt_ms,
        model.seed,
        key=model.block * 8 + int(pass_),
        max_delay_ms=config.max_delay_ms + 1.0,
        flush_subnormals=True,
    )
    source = partition.add_population(PoissonSource, "input", config.inputs)
    exc = partition.add_population(LifCondAdaptive, "exc", config.excitatory, **config.exc)
    inh = partition.add_population(LifCond, "inh", config.excitatory, **config.inh)
    partition.connect(source, exc, "ge", Dense(model.weights, model.delays_ms), TraceStdp(**config.stdp))
    partition.connect(exc, inh, "ge", OneToOne(config.w_exc_to_inh))
    partition.connect(inh, exc, "gi", AllToAllButSelf(config.w_inh_to_exc))
    exc.theta = model.theta_mv
    return partition
