"""How the report writes its quantities, in the Markdown and in the figures alike."""
import math


def fmt_us(v):
    if v < 1000:
        return f"{v:.0f} µs"
    return f"{v / 1000:.1f} ms" if v < 10000 else f"{v / 1000:.0f} ms"


def fmt_v(v):
    return "n/a" if math.isnan(v) else f"{v:.3f}"


def config_text(config, key, unit=""):
    """'0.6'-style mention of a config value (read_config's keys), or '' when unknown."""
    v = config.get(key)
    return "" if v is None else f"{v:g}{unit}"
