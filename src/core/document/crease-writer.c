/* SPDX-License-Identifier: GPL-3.0-or-later */
/* A thread that writes queued jobs in order (saves, autosaves), the newer of one tag
 * superseding the older still waiting, and reports each back in the main context. */
#include "config.h"

#include "crease-tsan.h"
#include "crease-writer.h"

typedef struct {
  char *tag;
  CreaseWriteFunc write;
  gpointer data;
  GDestroyNotify free_data;
  CreaseWrittenFunc done;
  gpointer user_data;
  GDestroyNotify free_user_data;
  GError *error;
} Job;

struct _CreaseWriter {
  GMutex lock;
  GCond cond;
  GThread *thread;
  GQueue waiting;           /* of Job, oldest first */
  Job *running;
  GQueue written;           /* of Job whose done is still to run */
  GSource *delivery;        /* in @context, while @written is not empty */
  GMainContext *context;
  gboolean quit;
};

static void
job_free (Job *job)
{
  if (job->data != NULL && job->free_data != NULL)
    job->free_data (job->data);
  if (job->free_user_data != NULL)
    job->free_user_data (job->user_data);
  g_clear_error (&job->error);
  g_free (job->tag);
  g_free (job);
}

static void
run_done (GQueue *jobs)
{
  Job *job;

  while ((job = g_queue_pop_head (jobs)) != NULL)
    {
      crease_tsan_acquire (job);
      job->done (job->error, job->user_data);
      job_free (job);
    }
}

static gboolean
deliver (gpointer data)
{
  CreaseWriter *self = data;
  GQueue jobs = G_QUEUE_INIT;

  crease_mutex_lock (&self->lock);
  jobs = self->written;
  g_queue_init (&self->written);
  g_clear_pointer (&self->delivery, g_source_unref);
  crease_mutex_unlock (&self->lock);
  run_done (&jobs);
  return G_SOURCE_REMOVE;
}

/* Called with the lock held. A job without @done is freed here, on the writer's thread:
 * its @user_data has no free function then, or one that may run anywhere. */
static void
finished (CreaseWriter *self, Job *job)
{
  self->running = NULL;
  if (job->done == NULL)
    {
      job_free (job);
      return;
    }
  crease_tsan_release (job);
  g_queue_push_tail (&self->written, job);
  if (self->delivery == NULL)
    {
      self->delivery = g_idle_source_new ();
      g_source_set_priority (self->delivery, G_PRIORITY_DEFAULT);
      g_source_set_callback (self->delivery, deliver, self, NULL);
      g_source_attach (self->delivery, self->context);
    }
}

static gpointer
thread_main (gpointer data)
{
  CreaseWriter *self = data;

  crease_mutex_lock (&self->lock);
  for (;;)
    {
      Job *job;

      while (g_queue_is_empty (&self->waiting) && !self->quit)
        crease_cond_wait (&self->cond, &self->lock);
      /* Quitting still writes everything queued: nothing the user asked for is lost. */
      if (g_queue_is_empty (&self->waiting))
        break;
      job = self->running = g_queue_pop_head (&self->waiting);
      crease_mutex_unlock (&self->lock);
      crease_tsan_acquire (job);
      job->write (job->data, &job->error);
      if (job->free_data != NULL)
        job->free_data (job->data);
      job->data = NULL;
      crease_mutex_lock (&self->lock);
      finished (self, job);
      g_cond_broadcast (&self->cond);
    }
  crease_mutex_unlock (&self->lock);
  return NULL;
}

CreaseWriter *
crease_writer_new (void)
{
  CreaseWriter *self = g_new0 (CreaseWriter, 1);

  g_mutex_init (&self->lock);
  g_cond_init (&self->cond);
  g_queue_init (&self->waiting);
  g_queue_init (&self->written);
  self->context = g_main_context_ref_thread_default ();
  return self;
}

static void
drop_delivery (CreaseWriter *self)
{
  if (self->delivery != NULL)
    {
      g_source_destroy (self->delivery);
      g_clear_pointer (&self->delivery, g_source_unref);
    }
}

void
crease_writer_free (CreaseWriter *self)
{
  if (self == NULL)
    return;
  crease_mutex_lock (&self->lock);
  self->quit = TRUE;
  g_cond_broadcast (&self->cond);
  crease_mutex_unlock (&self->lock);
  if (self->thread != NULL)
    g_thread_join (self->thread);
  drop_delivery (self);
  g_queue_clear_full (&self->written, (GDestroyNotify) job_free);
  g_main_context_unref (self->context);
  g_mutex_clear (&self->lock);
  g_cond_clear (&self->cond);
  g_free (self);
}

void
crease_writer_queue (CreaseWriter *self, const char *tag, CreaseWriteFunc write, gpointer data,
                     GDestroyNotify free_data, CreaseWrittenFunc done, gpointer user_data,
                     GDestroyNotify free_user_data)
{
  Job *job = g_new0 (Job, 1);
  GQueue dropped = G_QUEUE_INIT;

  g_return_if_fail (self != NULL && write != NULL);

  job->tag = g_strdup (tag);
  job->write = write;
  job->data = data;
  job->free_data = free_data;
  job->done = done;
  job->user_data = user_data;
  job->free_user_data = free_user_data;
  crease_tsan_release (job);

  crease_mutex_lock (&self->lock);
  for (GList *l = self->waiting.head; tag != NULL && l != NULL; )
    {
      GList *next = l->next;

      if (g_strcmp0 (((Job *) l->data)->tag, tag) == 0)
        {
          g_queue_push_tail (&dropped, l->data);
          g_queue_delete_link (&self->waiting, l);
        }
      l = next;
    }
  g_queue_push_tail (&self->waiting, job);
  if (self->thread == NULL)
    self->thread = g_thread_new ("crease-writer", thread_main, self);
  g_cond_broadcast (&self->cond);
  crease_mutex_unlock (&self->lock);
  g_queue_clear_full (&dropped, (GDestroyNotify) job_free);
}

gboolean
crease_writer_busy (CreaseWriter *self)
{
  gboolean busy;

  g_return_val_if_fail (self != NULL, FALSE);

  crease_mutex_lock (&self->lock);
  busy = self->running != NULL || !g_queue_is_empty (&self->waiting);
  crease_mutex_unlock (&self->lock);
  return busy;
}

void
crease_writer_flush (CreaseWriter *self)
{
  GQueue jobs = G_QUEUE_INIT;

  g_return_if_fail (self != NULL);

  crease_mutex_lock (&self->lock);
  while (self->running != NULL || !g_queue_is_empty (&self->waiting))
    crease_cond_wait (&self->cond, &self->lock);
  jobs = self->written;
  g_queue_init (&self->written);
  drop_delivery (self);
  crease_mutex_unlock (&self->lock);
  run_done (&jobs);
}

typedef struct {
  CreaseProject *project;
  char *path;
  CreaseWriteFunc then;
  gpointer then_data;
  GDestroyNotify free_then_data;
} Save;

static void
save_free (gpointer data)
{
  Save *save = data;

  crease_project_free (save->project);
  g_free (save->path);
  if (save->then_data != NULL && save->free_then_data != NULL)
    save->free_then_data (save->then_data);
  g_free (save);
}

static gboolean
save_run (gpointer data, GError **error)
{
  Save *save = data;

  if (!crease_project_save (save->project, save->path, error))
    return FALSE;
  return save->then == NULL || save->then (save->then_data, error);
}

void
crease_project_queue_save_full (CreaseWriter *writer, CreaseProject *project, const char *path,
                                CreaseWriteFunc then, gpointer then_data,
                                GDestroyNotify free_then_data, CreaseWrittenFunc done,
                                gpointer user_data, GDestroyNotify free_user_data)
{
  Save *save;

  g_return_if_fail (writer != NULL && project != NULL && path != NULL);

  save = g_new0 (Save, 1);
  save->project = project;
  save->path = g_strdup (path);
  save->then = then;
  save->then_data = then_data;
  save->free_then_data = free_then_data;
  crease_writer_queue (writer, NULL, save_run, save, save_free, done, user_data,
                       free_user_data);
}

void
crease_project_queue_save (CreaseWriter *writer, CreaseProject *project, const char *path,
                           CreaseWrittenFunc done, gpointer user_data,
                           GDestroyNotify free_user_data)
{
  crease_project_queue_save_full (writer, project, path, NULL, NULL, NULL, done, user_data,
                                  free_user_data);
}
