"""Many recordings at once: batches in input order (:mod:`~recognize.corpus.batch`),
the figures of a labelled corpus (:mod:`~recognize.corpus.evaluation`), its HTML
report (:mod:`~recognize.corpus.report`) and a result's text summary
(:mod:`~recognize.corpus.summary`)."""
