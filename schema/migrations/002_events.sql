-- Version 2: a log of job state changes, in order, for the HTTP event stream and for audits.
CREATE TABLE events (
  id     INTEGER PRIMARY KEY,
  at     TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  job_id INTEGER NOT NULL REFERENCES jobs (id),
  state  TEXT NOT NULL,
  detail TEXT NOT NULL DEFAULT ''
);
CREATE INDEX events_by_job ON events (job_id, id);
