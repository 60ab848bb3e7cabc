#pragma once
/// Everything a plugin author includes.
#include <alight/context.hpp>
#include <alight/message.hpp>
#include <alight/param.hpp>
#include <alight/plugin.hpp>
#include <alight/port.hpp>
#include <alight/stage.hpp>
#include <alight/status.hpp>
#include <alight/time.hpp>
