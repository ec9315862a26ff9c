#pragma once
// Every fastddsgen PubSubType (fcs::idl: link it, it brings Fast DDS), for the code that
// registers topics, e.g. through TypeInfo<T>::PubSubType, which fields.hpp only declares.
#include "actuatorsPubSubTypes.h"
#include "estimatePubSubTypes.h"
#include "faultsPubSubTypes.h"
#include "headerPubSubTypes.h"
#include "healthPubSubTypes.h"
#include "plantPubSubTypes.h"
#include "referencePubSubTypes.h"
#include "sensorsPubSubTypes.h"
