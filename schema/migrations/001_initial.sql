-- settler's store, version 1: campaigns of jobs, each job's attempts and its one result.
-- A job is one (I*, Re, theta0, d2) point at one fidelity; its identity is its normalised
-- parameters (params, and their hash key), so a point submitted twice is run once and shared
-- by the campaigns that asked for it (campaign_jobs).

CREATE TABLE campaigns (
  id           INTEGER PRIMARY KEY,
  name         TEXT NOT NULL UNIQUE,
  sweep        TEXT NOT NULL,                 -- the sweep document as submitted (JSON)
  priority     INTEGER NOT NULL DEFAULT 0,
  window_start INTEGER,                       -- minutes after local midnight; NULL: any time
  window_end   INTEGER,
  state        TEXT NOT NULL DEFAULT 'active' CHECK (state IN ('active', 'cancelled')),
  created_at   TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);

CREATE TABLE jobs (
  id               INTEGER PRIMARY KEY,
  key              TEXT NOT NULL UNIQUE,      -- hash of params: the job directory's name
  params           TEXT NOT NULL UNIQUE,      -- normalised parameters (canonical JSON)
  istar            REAL NOT NULL,
  re               REAL NOT NULL,
  theta0           REAL NOT NULL,
  d2               REAL NOT NULL,
  state            TEXT NOT NULL DEFAULT 'queued'
                   CHECK (state IN ('queued', 'running', 'done', 'diverged', 'failed', 'cancelled')),
  priority         INTEGER NOT NULL DEFAULT 0,
  threads          INTEGER NOT NULL DEFAULT 1 CHECK (threads >= 1),
  checkpoint_every INTEGER NOT NULL DEFAULT 2000 CHECK (checkpoint_every >= 1),
  attempts         INTEGER NOT NULL DEFAULT 0, -- starts, interrupted ones included
  failures         INTEGER NOT NULL DEFAULT 0, -- attempts that failed (not divergence)
  max_failures     INTEGER NOT NULL DEFAULT 3,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  pid              INTEGER,                   -- the worker while running
  message          TEXT NOT NULL DEFAULT '',
  created_at       TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  started_at       TEXT,
  finished_at      TEXT
);
CREATE INDEX jobs_by_state ON jobs (state, priority DESC, id);

CREATE TABLE campaign_jobs (
  campaign_id INTEGER NOT NULL REFERENCES campaigns (id),
  job_id      INTEGER NOT NULL REFERENCES jobs (id),
  PRIMARY KEY (campaign_id, job_id)
);
CREATE INDEX campaign_jobs_by_job ON campaign_jobs (job_id);

CREATE TABLE attempts (
  id          INTEGER PRIMARY KEY,
  job_id      INTEGER NOT NULL REFERENCES jobs (id),
  number      INTEGER NOT NULL,
  pid         INTEGER,
  resumed     INTEGER NOT NULL DEFAULT 0,     -- started from the job's checkpoint
  started_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  finished_at TEXT,
  exit_code   INTEGER,
  signal      INTEGER,
  outcome     TEXT,                           -- done | diverged | failed | interrupted | killed | cancelled | lost
  UNIQUE (job_id, number)
);

CREATE TABLE results (
  job_id             INTEGER PRIMARY KEY REFERENCES jobs (id),
  status             TEXT NOT NULL,           -- done | diverged
  re_measured        REAL,
  pattern            INTEGER,                 -- 1..10; NULL: unclassified
  contact_regime     TEXT,
  pattern_confidence REAL,
  contact_confidence REAL,
  steps              INTEGER,
  seconds            REAL,
  result             TEXT NOT NULL,           -- result.json as the run wrote it
  ingested_at        TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
);
