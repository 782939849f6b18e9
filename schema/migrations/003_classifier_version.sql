-- Version 3: the version of the classifier that labelled each result (analysis::kClassifierVersion;
-- 0: a result stored before versions were recorded), so that `settler reclassify` can relabel the
-- stored runs after the classifier changes instead of running the campaign again.
ALTER TABLE results ADD COLUMN classifier_version INTEGER NOT NULL DEFAULT 0;
