// shadediff::pipeline — what `shadediff validate` is given, as typed (file
// names, names), made into the options of validate (pipeline/validate.h) and
// of a class (pipeline/validate_class.h): the user's stages read, a bindings
// file loaded and checked, the reflection chosen, the references of a class
// rendered once, and each submission's child process.
#pragma once

#include <string>
#include <vector>

#include "pipeline/validate.h"
#include "pipeline/validate_class.h"

namespace shadediff::pipeline {

struct ValidateRequest {
    // The stages' files; with `bindings`, in place of the ones it names.
    std::string fragment, vertex;
    std::string bindings;    // a bindings file: a complete program as written
    std::string reflection;  // "phong" or "blinn-phong"; empty: the bindings', else the scene's
    std::string references;  // a folder of references rendered before (NAME.exr); empty: none
    int probeSize = 64;
    raster::Backend backend = raster::Backend::OSMesa;
};

// Throws Error(Usage) when neither a fragment stage nor bindings are given:
// call it before anything is read.
void checkValidateRequest(const ValidateRequest& r);

// The options that validate `r`'s shader on `scene`. Throws Error(Usage)
// for a reflection other than phong or blinn-phong (the shader interface's),
// the readers' errors for a file that cannot be read.
ValidateOptions validateOptions(const Scene& scene, const ValidateRequest& r);

// `shadediff validate --submissions`: a class.
struct ClassRequest {
    ValidateRequest validate;  // bindings (required), reflection, probe size, backend
    std::string scene;         // the SCENE argument as typed: each child loads it again
    std::string submissions;   // a glob of folders ("DIR/*")
    std::string dir;           // the class's folder; empty: out/validate-class
    std::string shard;         // "I/N"; empty: Slurm's array variables, else 1/1
    int jobs = 1;
    double timeoutSeconds = 60;
};

// The class's options but for its command: throws Error(Usage) without
// bindings or for a bad shard, before anything is read.
ClassOptions classOptions(const ClassRequest& c);

// Makes the class ready to run on `scene`: loads the bindings (which must
// name the stages' files: Error(BadInput) before any submission runs), finds
// the submissions, renders every probe's reference once into
// DIR/references/, and sets `o.command` to this executable validating one
// submission against them. Gives each child one llvmpipe thread unless
// LP_NUM_THREADS is set (the children are the parallelism).
std::vector<Submission> prepareClass(const Scene& scene, const ClassRequest& c, ClassOptions& o);

}  // namespace shadediff::pipeline
